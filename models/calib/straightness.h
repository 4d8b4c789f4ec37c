// Straightness of a chessboard's rows and columns: how far its corners lie from straight
// lines.  The plumb-line measure of residual lens distortion (0 for a perfect pin-hole view).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "calib/chessboard.h"

namespace lensvp::calib {

struct Straightness {
  double rms_px = 0;    // RMS distance of corners from their row's and column's fitted line
  double worst_px = 0;  // largest such distance
  int lines = 0;        // rows + columns measured
  int corners = 0;      // distances measured (each corner counts for its row and its column)
};

// Total-least-squares line through points: returns the unit normal n and offset c with
// n·p = c on the line.
void fit_line(const std::vector<Eigen::Vector2d>& pts, Eigen::Vector2d& normal, double& offset);

// Signed distances of each board corner from its row's line, then from its column's line,
// appended to `out` (rows first, then columns).  `corners` is row-major, board.cols a row.
void line_distances(const std::vector<Eigen::Vector2d>& corners, BoardSize board, std::vector<double>& out);

// Straightness of one or more views' corners (row-major each).
Straightness straightness(const std::vector<std::vector<Eigen::Vector2d>>& views, BoardSize board);
Straightness straightness(const std::vector<cv::Point2d>& corners, BoardSize board);

std::vector<Eigen::Vector2d> to_eigen(const std::vector<cv::Point2d>& pts);

}  // namespace lensvp::calib
