#include "calib/straightness.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace lensvp::calib {

void fit_line(const std::vector<Eigen::Vector2d>& pts, Eigen::Vector2d& normal, double& offset) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= double(pts.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) scatter += (p - mean) * (p - mean).transpose();
  // The normal is the direction of least spread: the eigenvector of the smaller eigenvalue
  // (eigenvalues come sorted ascending).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
  normal = eig.eigenvectors().col(0);
  offset = normal.dot(mean);
}

void line_distances(const std::vector<Eigen::Vector2d>& corners, BoardSize board, std::vector<double>& out) {
  std::vector<Eigen::Vector2d> line;
  const auto measure = [&](int first, int stride, int n) {
    line.clear();
    for (int i = 0; i < n; ++i) line.push_back(corners[std::size_t(first + i * stride)]);
    Eigen::Vector2d normal;
    double offset;
    fit_line(line, normal, offset);
    for (const auto& p : line) out.push_back(normal.dot(p) - offset);
  };
  for (int j = 0; j < board.rows; ++j) measure(j * board.cols, 1, board.cols);
  for (int i = 0; i < board.cols; ++i) measure(i, board.cols, board.rows);
}

Straightness straightness(const std::vector<std::vector<Eigen::Vector2d>>& views, BoardSize board) {
  std::vector<double> d;
  for (const auto& v : views) line_distances(v, board, d);
  Straightness s;
  double sum2 = 0;
  for (double x : d) sum2 += x * x, s.worst_px = std::max(s.worst_px, std::abs(x));
  s.corners = int(d.size());
  s.lines = int(views.size()) * (board.rows + board.cols);
  s.rms_px = d.empty() ? 0 : std::sqrt(sum2 / double(d.size()));
  return s;
}

std::vector<Eigen::Vector2d> to_eigen(const std::vector<cv::Point2d>& pts) {
  std::vector<Eigen::Vector2d> v;
  v.reserve(pts.size());
  for (const auto& p : pts) v.emplace_back(p.x, p.y);
  return v;
}

Straightness straightness(const std::vector<cv::Point2d>& corners, BoardSize board) {
  return straightness(std::vector<std::vector<Eigen::Vector2d>>{to_eigen(corners)}, board);
}

}  // namespace lensvp::calib
