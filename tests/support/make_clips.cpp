// Writes the video clips the video-input tests and scripts/bench-video use (cv::VideoWriter,
// FFmpeg): a camera-like scene (the test pattern panning, sensor noise, the frame number) so that frames differ, decoding costs what real footage costs, and a loop back
// to frame 0 is visible.
//   make_clips DIR [FRAMES]   (FRAMES default 48)
//   DIR/mjpg_pal.avi  mjpg_vga.avi  xvid_pal.avi  xvid_vga.avi   720x576 (PAL) and 640x480 (VGA)
//   DIR/mjpg_pal_corrupt.avi   mjpg_pal.avi with 4 KiB of its middle overwritten
//   DIR/xvid_pal_truncated.avi  xvid_pal.avi cut at 60 % of its bytes
//   DIR/raw_blank.avi   12 raw (I420) frames of zeros: what a header and zeros decodes to
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "core/correction.h"

namespace {

// Frame i of a scene `size` big: a larger still scene seen through a window that pans.
cv::Mat scene_frame(const cv::Mat& world, cv::Size size, int i, cv::RNG& rng) {
  const int dx = (world.cols - size.width) * (i % 24) / 24, dy = (world.rows - size.height) * (i % 16) / 16;
  cv::Mat f = world(cv::Rect(dx, dy, size.width, size.height)).clone();
  cv::Mat noise(size, CV_16SC3);
  rng.fill(noise, cv::RNG::NORMAL, 0, 5);
  cv::Mat f16;
  f.convertTo(f16, CV_16SC3);
  f16 += noise;
  f16.convertTo(f, CV_8UC3);
  cv::putText(f, std::to_string(i), {size.width / 10, size.height / 6}, cv::FONT_HERSHEY_SIMPLEX, 2.5,
              cv::Scalar(255, 255, 255), 5);
  return f;
}

// The scene: the test pattern (bars, grid, circles), half as large again as the clip.
cv::Mat make_world(cv::Size size) { return lensvp::core::test_pattern(size.width * 3 / 2, size.height * 3 / 2, 3); }

bool write_clip(const std::string& path, const char* fourcc, cv::Size size, int frames) {
  cv::VideoWriter w(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc(fourcc[0], fourcc[1], fourcc[2], fourcc[3]), 25,
                    size);
  if (!w.isOpened()) {
    std::cerr << "make_clips: OpenCV (FFmpeg) cannot write " << fourcc << " to " << path << "\n";
    return false;
  }
  const cv::Mat world = make_world(size);
  cv::RNG rng(12345);
  for (int i = 0; i < frames; ++i) w.write(scene_frame(world, size, i, rng));
  return true;
}

std::vector<char> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

bool write_bytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  return bool(out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::cerr << "usage: make_clips DIR [FRAMES]\n";
    return 2;
  }
  const std::string dir = argv[1];
  const int frames = argc > 2 ? std::atoi(argv[2]) : 48;
  if (frames < 2) {
    std::cerr << "make_clips: FRAMES must be 2 or more\n";
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);  // a fresh build tree has no such directory yet
  if (ec) {
    std::cerr << "make_clips: cannot create " << dir << ": " << ec.message() << "\n";
    return 1;
  }
  const cv::Size pal(720, 576), vga(640, 480);
  bool ok = write_clip(dir + "/mjpg_pal.avi", "MJPG", pal, frames) && write_clip(dir + "/mjpg_vga.avi", "MJPG", vga, frames) &&
            write_clip(dir + "/xvid_pal.avi", "XVID", pal, frames) && write_clip(dir + "/xvid_vga.avi", "XVID", vga, frames);
  // Uncompressed, so that empty frames still decode: every byte of the picture 0 (Y = U = V = 0).
  if (ok) {
    cv::VideoWriter w(dir + "/raw_blank.avi", cv::CAP_FFMPEG, cv::VideoWriter::fourcc('I', '4', '2', '0'), 25, vga);
    ok = w.isOpened();
    cv::Mat zeros(vga.height * 3 / 2, vga.width, CV_8UC1, cv::Scalar(0)), bgr;
    cv::cvtColor(zeros, bgr, cv::COLOR_YUV2BGR_I420);
    for (int i = 0; ok && i < 12; ++i) w.write(bgr);
  }
  if (!ok) return 1;
  std::vector<char> bytes = read_bytes(dir + "/mjpg_pal.avi");
  for (std::size_t i = bytes.size() / 2, end = std::min(bytes.size(), i + 4096); i < end; ++i) bytes[i] = char(i * 37);
  ok = write_bytes(dir + "/mjpg_pal_corrupt.avi", bytes);
  bytes = read_bytes(dir + "/xvid_pal.avi");
  bytes.resize(bytes.size() * 6 / 10);
  ok = ok && write_bytes(dir + "/xvid_pal_truncated.avi", bytes);
  if (!ok) std::cerr << "make_clips: cannot write into " << dir << "\n";
  return ok ? 0 : 1;
}
