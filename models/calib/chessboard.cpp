#include "calib/chessboard.h"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace lensvp::calib {

BoardSize parse_board(const std::string& text) {
  const auto x = text.find_first_of("xX");
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    std::size_t used = 0;
    const int cols = std::stoi(text.substr(0, x), &used);
    if (used != x) throw std::invalid_argument("junk");
    const std::string rest = text.substr(x + 1);
    const int rows = std::stoi(rest, &used);
    if (used != rest.size()) throw std::invalid_argument("junk");
    if (cols < 3 || rows < 3 || cols > 64 || rows > 64) throw std::invalid_argument("range");
    return {cols, rows};
  } catch (const std::exception&) {
    throw std::invalid_argument("board '" + text + "' is not WxH inner corners, each 3..64 (e.g. 9x6)");
  }
}

namespace {

// Board coordinates (u, v) in squares, origin at the board centre, to image pixels.
cv::Point2d board_to_image(cv::Size image, const BoardPose& pose, double u, double v) {
  const double cx = pose.centre.x < 0 ? (image.width - 1) / 2.0 : pose.centre.x;
  const double cy = pose.centre.y < 0 ? (image.height - 1) / 2.0 : pose.centre.y;
  const double a = pose.angle_deg * CV_PI / 180.0, c = std::cos(a), s = std::sin(a);
  const double x = u * pose.square_px, y = v * pose.square_px;
  return {cx + c * x - s * y, cy + s * x + c * y};
}

}  // namespace

std::vector<cv::Point2d> chessboard_corners(cv::Size image, BoardSize board, const BoardPose& pose) {
  std::vector<cv::Point2d> pts;
  // Squares: cols+1 by rows+1; inner corner (i, j) at (i+1, j+1) squares from the top-left.
  for (int j = 0; j < board.rows; ++j)
    for (int i = 0; i < board.cols; ++i)
      pts.push_back(board_to_image(image, pose, i + 1 - (board.cols + 1) / 2.0, j + 1 - (board.rows + 1) / 2.0));
  return pts;
}

cv::Mat render_chessboard(cv::Size image, BoardSize board, const BoardPose& pose) {
  cv::Mat img(image, CV_8UC1, cv::Scalar(255));
  constexpr int kShift = 8;  // sub-pixel vertex precision of cv::fillConvexPoly
  const auto fixed = [](cv::Point2d p) {
    return cv::Point(int(std::lround(p.x * (1 << kShift))), int(std::lround(p.y * (1 << kShift))));
  };
  const int nx = board.cols + 1, ny = board.rows + 1;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if ((i + j) % 2) continue;  // top-left square black
      const double u0 = i - nx / 2.0, v0 = j - ny / 2.0;
      const cv::Point quad[4] = {fixed(board_to_image(image, pose, u0, v0)), fixed(board_to_image(image, pose, u0 + 1, v0)),
                                 fixed(board_to_image(image, pose, u0 + 1, v0 + 1)),
                                 fixed(board_to_image(image, pose, u0, v0 + 1))};
      cv::fillConvexPoly(img, quad, 4, cv::Scalar(0), cv::LINE_AA, kShift);
    }
  return img;
}

BoardPose centred_pose(cv::Size image, BoardSize board, double fill, double angle_deg) {
  BoardPose p;
  // The board with its one-square white margin: (cols + 3) x (rows + 3) squares.
  p.square_px = fill * std::min(image.width / double(board.cols + 3), image.height / double(board.rows + 3));
  p.angle_deg = angle_deg;
  return p;
}

CornerSearch find_corners(const cv::Mat& image, BoardSize board, bool identify_other) {
  cv::Mat grey;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else
    grey = image;
  CornerSearch r;
  // At least 4 px a square (OpenCV's detector asserts on tiny images).
  if (grey.cols < 4 * (board.cols + 3) || grey.rows < 4 * (board.rows + 3)) return r;
  std::vector<cv::Point2f> pts;
  // Without identify_other (a frame merely looked at for a board) the quick check first: a
  // frame with no board then costs milliseconds, not the full search.
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | (identify_other ? 0 : cv::CALIB_CB_FAST_CHECK);
  r.found = cv::findChessboardCorners(grey, board.cv(), pts, flags);
  if (!r.found) {
    if (!identify_other) return r;
    cv::Mat meta;
    std::vector<cv::Point2f> any;
    try {
      if (cv::findChessboardCornersSB(grey, {3, 3}, any, cv::CALIB_CB_LARGER, meta) && !meta.empty()) {
        if (meta.cols == board.cols && meta.rows == board.rows && int(any.size()) == board.cols * board.rows) {
          r.found = true;  // the sector-based detector found the very board asked for: take it
          pts = any;
        } else {
          r.other_size = BoardSize{meta.cols, meta.rows};
        }
      }
    } catch (const cv::Exception&) {
      // no board of any size to name
    }
    if (!r.found) return r;
  }
  // Refinement window: a quarter of the smallest corner spacing, 2..11 px.
  double spacing = 1e9;
  for (int j = 0; j < board.rows; ++j)
    for (int i = 0; i + 1 < board.cols; ++i)
      spacing = std::min(spacing, double(cv::norm(pts[std::size_t(j * board.cols + i + 1)] - pts[std::size_t(j * board.cols + i)])));
  const int win = std::clamp(int(spacing / 4), 2, 11);
  cv::cornerSubPix(grey, pts, {win, win}, {-1, -1},
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  for (const auto& p : pts) r.corners.emplace_back(p.x, p.y);
  return r;
}

}  // namespace lensvp::calib
