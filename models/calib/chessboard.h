// Chessboards: rendering a synthetic one, finding one's inner corners in an image.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace lensvp::calib {

// Inner corners per row and per column, as OpenCV counts them: "9x6" is a board of 10 x 7
// squares with 9 corners along each of its 6 corner rows.
struct BoardSize {
  int cols = 9;  // corners along a row
  int rows = 6;  // corners along a column
  cv::Size cv() const { return {cols, rows}; }
  std::string str() const { return std::to_string(cols) + "x" + std::to_string(rows); }
  bool operator==(const BoardSize& o) const { return cols == o.cols && rows == o.rows; }
};
BoardSize parse_board(const std::string& text);  // "WxH", each 3..64; std::invalid_argument

// Where and how a synthetic board lies in the (undistorted) image.
struct BoardPose {
  double square_px = 40;          // side of one square
  cv::Point2d centre{-1, -1};     // board centre in pixels; < 0: the image centre
  double angle_deg = 0;           // rotation about its centre
};

// A white image with a black-and-white chessboard drawn by OpenCV (anti-aliased filled
// polygons at 1/256 px precision), 8-bit grey.  The board keeps a white margin one
// square wide, which corner finding needs.
cv::Mat render_chessboard(cv::Size image, BoardSize board, const BoardPose& pose);
// The inner corners of that board, row-major (rows of `cols` corners), in pixels.
std::vector<cv::Point2d> chessboard_corners(cv::Size image, BoardSize board, const BoardPose& pose);
// A pose that fills about `fill` of the image's smaller side (the default test view).
BoardPose centred_pose(cv::Size image, BoardSize board, double fill = 0.8, double angle_deg = 0);

// Result of looking for a board in one image.
struct CornerSearch {
  bool found = false;
  std::vector<cv::Point2d> corners;    // row-major, refined by cornerSubPix
  std::optional<BoardSize> other_size; // not found: a board of this size is there instead
};

// findChessboardCorners then cornerSubPix.  When the board asked for is not there, looks
// for a chessboard of any size (findChessboardCornersSB, CALIB_CB_LARGER) so that the
// caller can say "shows a 7x5 board" (identify_other; costs a second search).
CornerSearch find_corners(const cv::Mat& image, BoardSize board, bool identify_other = true);

}  // namespace lensvp::calib
