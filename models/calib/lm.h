// What both fits of k share (fit.cpp: straightness of boards; camera.cpp: an OpenCV model):
// the parameter vector, Eigen's Levenberg-Marquardt with a numerical Jacobian, and the
// centre's rounding to the hardware's half pixels.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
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

// A centre coordinate as the CENTRE register holds it: half pixels, inside 0..n-1 (a fitted
// centre outside the image is refused, not pinned to the border).
inline double half_pixel(double v, int n) {
  const double h = std::round(2.0 * v) / 2.0;
  if (!(h >= 0 && h <= n - 1)) {
    std::ostringstream m;
    m << "the fitted centre (" << v << ") lies outside the image (0.." << n - 1
      << "): give more views of the board, or drop --fit-centre";
    throw std::invalid_argument(m.str());
  }
  return h;
}

template <class Cost>
int levenberg_marquardt(const Cost& cost, Eigen::VectorXd& x) {
  Eigen::NumericalDiff<Cost> diff(cost);
  Eigen::LevenbergMarquardt<Eigen::NumericalDiff<Cost>> lm(diff);
  lm.parameters.xtol = 1e-12;
  lm.parameters.ftol = 1e-12;
  lm.parameters.maxfev = 2000;
  const Eigen::LevenbergMarquardtSpace::Status status = lm.minimize(x);
  if (status == Eigen::LevenbergMarquardtSpace::ImproperInputParameters ||
      status == Eigen::LevenbergMarquardtSpace::TooManyFunctionEvaluation || !x.allFinite())
    throw std::invalid_argument("the fit did not converge (Levenberg-Marquardt status " + std::to_string(int(status)) +
                                "): the boards give too little to fit");
  // cost evaluations: the steps' and the numerical Jacobians' (n + 1 each, forward differences)
  return int(lm.nfev + lm.njev * (x.size() + 1));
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
