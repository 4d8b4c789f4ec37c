#include "cli/image_io.h"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>  // the IMREAD_* flags (header only: the calls go through the media plugin)
#include <opencv2/imgproc.hpp>

#include "cli/commands.h"
#include "core/correction.h"
#include "media/media.h"

namespace lensvp::cli {

cv::Mat read_image(const std::string& path) {
  if (path == "@pattern") return core::test_pattern(640, 480, 3);
  if (const std::string problem = media::input_file_problem(path); !problem.empty())
    throw UsageError("cannot read '" + path + "': " + problem);
  cv::Mat img;
  try {
    img = media::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (img.empty()) throw UsageError("cannot read '" + path + "': not an image format OpenCV can decode");
  if (img.depth() != CV_8U) {
    double lo, hi;
    cv::minMaxLoc(img.reshape(1), &lo, &hi);
    img.convertTo(img, CV_8U, img.depth() == CV_16U ? 1.0 / 257.0 : 255.0 / std::max(hi, 1e-9));
  }
  if (img.channels() == 4) cv::cvtColor(img, img, cv::COLOR_BGRA2BGR);
  if (img.channels() != 1 && img.channels() != 3)
    throw UsageError("cannot use '" + path + "': " + std::to_string(img.channels()) + " channels (grey, colour or colour+alpha allowed)");
  return img;
}

void write_image(const std::string& path, const cv::Mat& img, bool overwrite) {
  if (!overwrite && std::filesystem::exists(path))
    throw UsageError("'" + path + "' exists; pass --force to overwrite it");
  bool ok = false;
  try {
    ok = media::imwrite(path, img);
  } catch (const cv::Exception& e) {
    throw UsageError("cannot write '" + path + "': " + e.err);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  if (!ok) throw UsageError("cannot write '" + path + "': OpenCV cannot write this extension (e.g. .png, .jpg, .tif, .pgm)");
}

}  // namespace lensvp::cli
