#include "calib/fit.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

namespace lensvp::calib {

namespace {

double radius2(const core::CorrectionConfig& cfg) {
  return double(core::norm_radius2_q2(cfg.width, cfg.height, cfg.norm)) / 4.0;
}

// Straightness residuals as a function of the parameters, for Eigen's Levenberg-Marquardt.
// Parameters: k, and (fit_centre) the centre's offset from the image centre in units of R
// (all three then of order 0.1: a well-conditioned step for the numerical Jacobian).
struct StraightnessCost {
  using Scalar = double;
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };

  const std::vector<std::vector<cv::Point2d>>* views;
  BoardSize board;
  core::CorrectionConfig base;  // size, norm; the centre when it is not fitted
  int n_params, n_values;

  core::CorrectionConfig config(const Eigen::VectorXd& x) const {
    core::CorrectionConfig c = base;
    c.k = x[0];
    if (x.size() == 3) {
      const double r = std::sqrt(radius2(base));
      c.centre_x = (base.width - 1) / 2.0 + x[1] * r;
      c.centre_y = (base.height - 1) / 2.0 + x[2] * r;
    }
    return c;
  }
  int inputs() const { return n_params; }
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

core::CorrectionConfig run_lm(StraightnessCost cost, Eigen::VectorXd x, int& evaluations) {
  Eigen::NumericalDiff<StraightnessCost> diff(cost);
  Eigen::LevenbergMarquardt<Eigen::NumericalDiff<StraightnessCost>> lm(diff);
  lm.parameters.xtol = 1e-12;
  lm.parameters.ftol = 1e-12;
  lm.parameters.maxfev = 2000;
  lm.minimize(x);
  evaluations += int(lm.nfev);
  return cost.config(x);
}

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
  StraightnessCost cost{&views, board, {}, 1, int(views.size()) * 2 * board.cols * board.rows};
  cost.base.width = image.width;
  cost.base.height = image.height;
  cost.base.norm = norm;
  cost.base.k = 0;
  std::vector<std::vector<Eigen::Vector2d>> found;
  for (const auto& v : views) found.push_back(to_eigen(v));
  r.before = straightness(found, board);

  core::CorrectionConfig cfg = cost.base;
  if (fit_centre) {
    cost.n_params = 3;
    cfg = run_lm(cost, Eigen::Vector3d::Zero(), r.iterations);
    // The core holds the centre in half pixels: round it, then fit k for that centre.
    cost.base.centre_x = std::round(2.0 * cfg.centre_x) / 2.0;
    cost.base.centre_y = std::round(2.0 * cfg.centre_y) / 2.0;
    cost.n_params = 1;
  }
  cfg = run_lm(cost, Eigen::VectorXd::Constant(1, fit_centre ? cfg.k : 0.0), r.iterations);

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
  std::vector<std::vector<Eigen::Vector2d>> corrected;
  for (const auto& v : views) corrected.push_back(undistort_points(cfg, v));
  r.after = straightness(corrected, board);
  return r;
}

}  // namespace lensvp::calib
