// Fitting the 2003 paper's one-parameter model r_u = r_d (1 + k r_d²) to chessboard views
// by making the board's rows and columns straight again (plumb-line calibration).
//
// Model and normalisation: exactly the core's (models/core/mapping.h).  A corner found at
// p_d in the distorted camera image appears in the corrected image at
//   p_u = c + (p_d - c) (1 + k |p_d - c|² / R²)
// with R² = core::norm_radius2_q2(W, H, norm) / 4 (half diagonal² for corner, (W/2)² for
// edge).  The core's correction maps output p_u to input c + (p_u - c) M(k |p_u - c|²/R²),
// and M solves r_d = r_u M, r_u = r_d (1 + k r_d²) exactly: p_u is the very pixel of the
// core's output that shows the corner, so the fitted k is the k `lensvp correct --k` takes.
#pragma once

#include <limits>

#include <opencv2/core.hpp>
#include <vector>

#include "calib/straightness.h"
#include "core/mapping.h"

namespace lensvp::calib {

// Where a distorted-image point appears in the corrected image (cfg's centre as given,
// unrounded; cfg.width/height and cfg.norm set R²).
cv::Point2d undistort_point(const core::CorrectionConfig& cfg, cv::Point2d p_d);
std::vector<Eigen::Vector2d> undistort_points(const core::CorrectionConfig& cfg, const std::vector<cv::Point2d>& p_d);

// RMS straightness below which a view counts as straight (sub-pixel corner noise).
constexpr double kStraightPx = 0.1;

struct FitResult {
  core::CorrectionConfig cfg;  // fitted k and centre (centre in half pixels, as the core holds it)
  Straightness before;         // the views as found (k = 0)
  Straightness after;          // the views corrected with cfg
  int evaluations = 0;         // Levenberg-Marquardt cost evaluations
  // With fit_centre: the standard errors of the fitted centre, px (x, y), from the fit's
  // Jacobian at its solution: the residual variance times (J^T J)^-1.  Infinite when the
  // views do not constrain the centre (no distortion to see, or too little spread).
  cv::Point2d centre_sigma_px{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
};

// The views constrain the centre of distortion when both its standard errors are below this
// (the CENTRE register holds half pixels).
constexpr double kCentreConstrainedPx = 1.0;

// One fit over all views (one camera, one k).  Cost: the sum over every view, board row and
// board column of the squared distances of the corrected corners from their total-least-
// squares line.  Fitted: k, and with fit_centre the centre of distortion too (then rounded
// to the core's half pixels and k refitted for that centre).  The centre is otherwise the
// image centre.  Throws std::invalid_argument when the views show pincushion distortion
// (k < 0; but views straight to kStraightPx RMS as found give k = 0) or k leaves the LUT's
// range (the core's message).
FitResult fit_barrel(const std::vector<std::vector<cv::Point2d>>& views, BoardSize board, cv::Size image,
                     core::Normalisation norm, bool fit_centre);

}  // namespace lensvp::calib
