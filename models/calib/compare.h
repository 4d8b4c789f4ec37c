// Quality of the platform's one-parameter correction against OpenCV's own undistortion of
// the same camera (full model): PSNR and straightness side by side.
#pragma once

#include <optional>

#include "calib/camera.h"
#include "calib/chessboard.h"
#include "calib/straightness.h"

namespace lensvp::calib {

// The synthetic scene the comparison uses without a frame of its own: the undistorted board
// (ground truth), 0.9 of the image's smaller side.
cv::Mat virtual_scene(cv::Size size, BoardSize board);

struct UndistortComparison {
  bool ground_truth = false;    // synthetic: the camera's view of virtual_scene, truth known
  cv::Mat frame;                // the distorted camera frame
  cv::Mat core_image;           // core::correct_image with the one-parameter k (cache1)
  cv::Mat opencv_image;         // cv::undistort with the full model
  double psnr_core_db = 0;      // vs the ground truth (when known)
  double psnr_opencv_db = 0;
  double psnr_core_vs_opencv_db = 0;
  std::optional<Straightness> frame_straightness, core_straightness, opencv_straightness;  // board found
};

// frame empty: the camera's (camera_distort) view of virtual_scene, compared with it.
UndistortComparison compare_undistortion(const CameraModel& cam, const core::CorrectionConfig& one_parameter,
                                         BoardSize board, const cv::Mat& frame = cv::Mat());

// Straightness of the board in an image, if it shows one of that size.
std::optional<Straightness> board_straightness(const cv::Mat& image, BoardSize board);

}  // namespace lensvp::calib
