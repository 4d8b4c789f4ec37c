#include "calib/fit.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/LU>

#include "calib/lm.h"

namespace lensvp::calib {

namespace {

double radius2(const core::CorrectionConfig& cfg) {
  return double(core::norm_radius2_q2(cfg.width, cfg.height, cfg.norm)) / 4.0;
}

// Straightness residuals as a function of the parameters: every view's corner distances
// from their rows' and columns' lines after the undistortion.
struct StraightnessCost : detail::ModelCost {
  const std::vector<std::vector<cv::Point2d>>* views = nullptr;
  BoardSize board;
  int n_values = 0;

  int values() const { return n_values; }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    const core::CorrectionConfig c = config(x);
    std::vector<double> d;
    d.reserve(std::size_t(n_values));
    for (const auto& v : *views) line_distances(undistort_points(c, v), board, d);
    f = Eigen::Map<const Eigen::VectorXd>(d.data(), Eigen::Index(d.size()));
    return 0;
  }
};

}  // namespace

cv::Point2d undistort_point(const core::CorrectionConfig& cfg, cv::Point2d p_d) {
  const double cx = cfg.cx(), cy = cfg.cy();
  const double xd = p_d.x - cx, yd = p_d.y - cy;
  const double g = 1.0 + cfg.k * (xd * xd + yd * yd) / radius2(cfg);  // r_u / r_d
  return {cx + xd * g, cy + yd * g};
}

std::vector<Eigen::Vector2d> undistort_points(const core::CorrectionConfig& cfg, const std::vector<cv::Point2d>& p_d) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(p_d.size());
  for (const auto& p : p_d) {
    const cv::Point2d u = undistort_point(cfg, p);
    out.emplace_back(u.x, u.y);
  }
  return out;
}

FitResult fit_barrel(const std::vector<std::vector<cv::Point2d>>& views, BoardSize board, cv::Size image,
                     core::Normalisation norm, bool fit_centre) {
  if (views.empty()) throw std::invalid_argument("no chessboard views to fit");
  FitResult r;
  StraightnessCost cost;
  cost.views = &views;
  cost.board = board;
  cost.n_values = int(views.size()) * 2 * board.cols * board.rows;
  cost.base.width = image.width;
  cost.base.height = image.height;
  cost.base.norm = norm;
  std::vector<std::vector<Eigen::Vector2d>> found;
  for (const auto& v : views) found.push_back(to_eigen(v));
  r.before = straightness(found, board);

  core::CorrectionConfig cfg = detail::fit_k(cost, 0.0, fit_centre, r.evaluations);
  // Boards straight to within corner-finding noise: no distortion to correct, whatever sign
  // the noise gives k.
  if (cfg.k < 0 && r.before.rms_px < kStraightPx) cfg.k = 0;
  if (cfg.k < 0) {
    std::ostringstream e;
    e << "the boards show pincushion distortion (k = " << cfg.k
      << "); the one-parameter barrel model of the hardware holds k >= 0 only";
    throw std::invalid_argument(e.str());
  }
  core::make_pipeline_params(cfg);  // k*r_u^2 inside the LUT, centre inside the image
  r.cfg = cfg;
  if (fit_centre) {
    // The centre's standard errors at the solution (k, dx, dy), by the numerical Jacobian.
    cost.n_params = 3;
    const double rr = std::sqrt(cost.radius2());
    Eigen::VectorXd x(3);
    x << cfg.k, (cfg.cx() - cost.base.cx()) / rr, (cfg.cy() - cost.base.cy()) / rr;
    Eigen::NumericalDiff<StraightnessCost> diff(cost);
    Eigen::MatrixXd jac(cost.values(), 3);
    Eigen::VectorXd f(cost.values());
    diff.df(x, jac);
    cost(x, f);
    const double dof = std::max(1, cost.values() - 3);
    const Eigen::Matrix3d jtj = jac.transpose() * jac;
    Eigen::FullPivLU<Eigen::Matrix3d> lu(jtj);
    if (lu.isInvertible() && lu.rcond() > 1e-14) {
      const Eigen::Matrix3d cov = lu.inverse() * (f.squaredNorm() / dof);
      if (cov(1, 1) >= 0 && cov(2, 2) >= 0) r.centre_sigma_px = {std::sqrt(cov(1, 1)) * rr, std::sqrt(cov(2, 2)) * rr};
    }
  }
  std::vector<std::vector<Eigen::Vector2d>> corrected;
  for (const auto& v : views) corrected.push_back(undistort_points(cfg, v));
  r.after = straightness(corrected, board);
  return r;
}

}  // namespace lensvp::calib
