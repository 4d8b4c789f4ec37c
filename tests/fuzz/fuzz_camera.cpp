// libFuzzer: the OpenCV camera file reader (calib::read_camera: bounds, nesting, then
// cv::FileStorage).  OpenCV's parser reports malformed text as cv::Exception, which
// read_camera turns into its one line.
#include <opencv2/core/utility.hpp>

#include "calib/camera.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cv::redirectError([](int, const char*, const char*, const char*, int, void*) { return 0; });  // no OpenCV banner
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lensvp::fuzz::as_file(data, size, ".yaml");
  lensvp::fuzz::expect_accept_or_one_line([&] { lensvp::calib::read_camera(path, false); });
  return 0;
}
