// An OpenCV camera calibration (pin-hole camera matrix + distortion coefficients, as
// cv::calibrateCamera produces them) and its best one-parameter approximation.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "core/mapping.h"

namespace lensvp::calib {

struct CameraModel {
  cv::Mat camera_matrix;  // 3x3 CV_64F: fx 0 cx / 0 fy cy / 0 0 1
  cv::Mat dist_coeffs;    // 1xN CV_64F, N = 4, 5, 8, 12 or 14 (k1 k2 p1 p2 [k3 [k4 k5 k6 [s1..s4 [tx ty]]]])
  cv::Size size;          // image_width x image_height
};

// Reads a cv::FileStorage file (YAML, also XML/JSON) with the nodes camera_matrix,
// distortion_coefficients, image_width and image_height, as OpenCV's calibration sample
// writes them.  Throws std::invalid_argument naming the file and the node.  Without
// need_size the image size nodes may be absent (size stays 0x0; the caller supplies it).
// A file larger than kMaxCameraFileBytes, or nesting deeper than kMaxCameraNesting
// (OpenCV's parser would overflow its stack), is refused before OpenCV sees it; image_width
// and image_height must be integers in 2..core::kMaxDimension, the matrices finite.
constexpr std::size_t kMaxCameraFileBytes = std::size_t(4) << 20;
constexpr int kMaxCameraNesting = 64;
CameraModel read_camera(const std::string& path, bool need_size = true);
void write_camera(const std::string& path, const CameraModel& cam);

// The full model's correction map, output (undistorted) pixel -> distorted input pixel,
// exactly the one cv::undistort uses (new camera matrix = the camera matrix).  CV_32FC1.
void camera_maps(const CameraModel& cam, cv::Mat& map_x, cv::Mat& map_y);
// What the camera sees of an undistorted scene: every distorted pixel samples the scene
// where cv::undistortPoints (iterated to 1e-10) puts it.  INTER_CUBIC, BORDER_REPLICATE,
// like core::barrel_distort.
cv::Mat camera_distort(const cv::Mat& undistorted, const CameraModel& cam);

// The one-parameter k closest to the camera: least squares, over the output pixels on an
// 8 px grid whose full-model input lies inside the image, of the distance between the input
// pixel the core would read (c + (p_u - c) M(k r_u²/R²)) and the one the full model reads.
struct CameraFit {
  core::CorrectionConfig cfg;  // k, centre (half pixels), size, norm
  double rms_px = 0;           // the loss: RMS of that distance, px of the input image
  double worst_px = 0;         // and its largest value
  int samples = 0;             // grid points compared
};
// Centre: the principal point (rounded to half pixels), or fitted with fit_centre.
CameraFit fit_camera(const CameraModel& cam, core::Normalisation norm, bool fit_centre, int grid_step = 8);

}  // namespace lensvp::calib
