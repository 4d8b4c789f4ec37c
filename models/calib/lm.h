// What both fits of k share (fit.cpp: straightness of boards; camera.cpp: an OpenCV model):
// the parameter vector, Eigen's Levenberg-Marquardt with a numerical Jacobian, and the
// centre's rounding to the hardware's half pixels.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

#include "core/mapping.h"

namespace lensvp::calib::detail {

// Base of a cost: parameters x = (k) or (k, dx, dy), the centre = origin + (dx, dy)·R (R the
// normalisation radius: all three of order 0.1, a well-conditioned step for the Jacobian).
// A cost adds values() and operator()(x, residuals).
struct ModelCost {
  using Scalar = double;
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };

  core::CorrectionConfig base;  // size, norm; centre_x/y: the origin (and the centre when not fitted)
  int n_params = 1;

  int inputs() const { return n_params; }
  double radius2() const { return double(core::norm_radius2_q2(base.width, base.height, base.norm)) / 4.0; }
  core::CorrectionConfig config(const Eigen::VectorXd& x) const {
    core::CorrectionConfig c = base;
    c.k = x[0];
    if (x.size() == 3) {
      const double r = std::sqrt(radius2());
      c.centre_x = base.cx() + x[1] * r;
      c.centre_y = base.cy() + x[2] * r;
    }
    return c;
  }
};

// A centre coordinate as the CENTRE register holds it: half pixels, inside 0..n-1.
inline double half_pixel(double v, int n) { return std::clamp(std::round(2.0 * v) / 2.0, 0.0, double(n - 1)); }

template <class Cost>
int levenberg_marquardt(const Cost& cost, Eigen::VectorXd& x) {
  Eigen::NumericalDiff<Cost> diff(cost);
  Eigen::LevenbergMarquardt<Eigen::NumericalDiff<Cost>> lm(diff);
  lm.parameters.xtol = 1e-12;
  lm.parameters.ftol = 1e-12;
  lm.parameters.maxfev = 2000;
  lm.minimize(x);
  return int(lm.nfev);
}

// k from k0 with the centre at cost.base's; with fit_centre the centre as well, then rounded
// to half pixels (the CENTRE register is Q.1) inside the image, and k refitted for it.
// Counts the cost's evaluations into `evaluations`.
template <class Cost>
core::CorrectionConfig fit_k(Cost cost, double k0, bool fit_centre, int& evaluations) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(fit_centre ? 3 : 1);
  x[0] = k0;
  cost.n_params = int(x.size());
  evaluations += levenberg_marquardt(cost, x);
  core::CorrectionConfig cfg = cost.config(x);
  if (!fit_centre) return cfg;
  cost.base.centre_x = half_pixel(cfg.centre_x, cfg.width);
  cost.base.centre_y = half_pixel(cfg.centre_y, cfg.height);
  cost.n_params = 1;
  Eigen::VectorXd k = Eigen::VectorXd::Constant(1, cfg.k);
  evaluations += levenberg_marquardt(cost, k);
  return cost.config(k);
}

}  // namespace lensvp::calib::detail
