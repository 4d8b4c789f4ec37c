#include "calib/compare.h"

#include <opencv2/calib3d.hpp>
#include <stdexcept>

#include "core/correction.h"

namespace lensvp::calib {

cv::Mat virtual_scene(cv::Size size, BoardSize board) { return render_chessboard(size, board, centred_pose(size, board, 0.9)); }

std::optional<Straightness> board_straightness(const cv::Mat& image, BoardSize board) {
  const CornerSearch s = find_corners(image, board);
  if (!s.found) return std::nullopt;
  return straightness(s.corners, board);
}

UndistortComparison compare_undistortion(const CameraModel& cam, const core::CorrectionConfig& one_parameter,
                                         BoardSize board, const cv::Mat& frame) {
  UndistortComparison r;
  cv::Mat truth;
  if (frame.empty()) {
    truth = virtual_scene(cam.size, board);
    r.frame = camera_distort(truth, cam);
    r.ground_truth = true;
  } else {
    if (frame.size() != cam.size)
      throw std::invalid_argument("frame is " + std::to_string(frame.cols) + "x" + std::to_string(frame.rows) +
                                  ", the camera's images are " + std::to_string(cam.size.width) + "x" +
                                  std::to_string(cam.size.height));
    r.frame = frame;
  }
  const core::MagnificationLut lut;
  r.core_image = core::correct_image(r.frame, one_parameter, core::InterpVariant::cache1, lut).image;
  cv::undistort(r.frame, r.opencv_image, cam.camera_matrix, cam.dist_coeffs);
  if (r.ground_truth) {
    r.psnr_core_db = core::compare(r.core_image, truth).psnr_db;
    r.psnr_opencv_db = core::compare(r.opencv_image, truth).psnr_db;
  }
  r.psnr_core_vs_opencv_db = core::compare(r.core_image, r.opencv_image).psnr_db;
  r.frame_straightness = board_straightness(r.frame, board);
  r.core_straightness = board_straightness(r.core_image, board);
  r.opencv_straightness = board_straightness(r.opencv_image, board);
  return r;
}

}  // namespace lensvp::calib
