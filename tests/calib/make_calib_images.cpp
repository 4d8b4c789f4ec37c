// Writes the generated inputs the calibrate CLI test uses (tests/cli/calibrate_test.cmake):
//   view_a/b/c.png  a 9x6 board in three poses, barrel-distorted with k = 0.25 (corner)
//   run_view.png    a smaller 9x6 board, same k (fits the rc100's capture window)
//   board_7x5.png   a 7x5 board;  noboard.png  the test pattern;  small.png  a 320x240 board
//   camera5.yaml    an OpenCV 5-coefficient camera;  camera_view.png  its view of a 9x6 board
//   hd_view(_b).png  a 1280x720 9x6 board (two poses) barrel-distorted with k = 0.03 (the hd720 default lens)
//   camera_hd720.yaml  a milder 5-coefficient 1280x720 camera (its mesh fits the fine resampler)
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "calib/camera.h"
#include "calib/chessboard.h"
#include "calib/compare.h"
#include "core/correction.h"

int main(int argc, char** argv) {
  using namespace lensvp;
  if (argc != 2) {
    std::cerr << "usage: make_calib_images DIR\n";
    return 2;
  }
  const std::string dir = argv[1];
  const cv::Size size{640, 480};
  const calib::BoardSize board{9, 6};
  core::CorrectionConfig k25;
  k25.k = 0.25;
  const auto save = [&](const std::string& name, const cv::Mat& img) {
    if (!cv::imwrite(dir + "/" + name, img)) throw std::runtime_error("cannot write " + name);
  };
  save("view_a.png", core::barrel_distort(calib::render_chessboard(size, board, calib::centred_pose(size, board, 0.95)), k25));
  save("view_b.png", core::barrel_distort(calib::render_chessboard(size, board, calib::centred_pose(size, board, 0.85, 7)), k25));
  calib::BoardPose shifted = calib::centred_pose(size, board, 0.6, -4);
  shifted.centre = {250, 200};
  save("view_c.png", core::barrel_distort(calib::render_chessboard(size, board, shifted), k25));
  save("run_view.png", core::barrel_distort(calib::render_chessboard(size, board, calib::centred_pose(size, board, 0.7, 3)), k25));
  const calib::BoardSize other{7, 5};
  save("board_7x5.png", calib::render_chessboard(size, other, calib::centred_pose(size, other, 0.8)));
  save("noboard.png", core::test_pattern(640, 480, 3));
  save("small.png", calib::render_chessboard({320, 240}, board, calib::centred_pose({320, 240}, board, 0.8)));
  calib::CameraModel cam;
  cam.size = size;
  cam.camera_matrix = (cv::Mat_<double>(3, 3) << 520, 0, 321.7, 0, 515, 238.2, 0, 0, 1);
  cam.dist_coeffs = (cv::Mat_<double>(1, 5) << -0.28, 0.09, 0.0008, -0.0005, -0.012);
  calib::write_camera(dir + "/camera5.yaml", cam);
  save("camera_view.png", calib::camera_distort(calib::virtual_scene(size, board), cam));
  const cv::Size hd_size{1280, 720};
  core::CorrectionConfig k03;
  k03.k = 0.03;
  save("hd_view.png", core::barrel_distort(calib::render_chessboard(hd_size, board, calib::centred_pose(hd_size, board, 0.9)), k03));
  save("hd_view_b.png", core::barrel_distort(calib::render_chessboard(hd_size, board, calib::centred_pose(hd_size, board, 0.97, 6)), k03));
  calib::CameraModel hd;
  hd.size = hd_size;
  hd.camera_matrix = (cv::Mat_<double>(3, 3) << 1100, 0, 641.3, 0, 1098, 358.9, 0, 0, 1);
  hd.dist_coeffs = (cv::Mat_<double>(1, 5) << -0.06, 0.01, 0.0002, -0.0001, 0.0);
  calib::write_camera(dir + "/camera_hd720.yaml", hd);
  return 0;
}
