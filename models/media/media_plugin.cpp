// liblensvp_media.so: OpenCV's imgcodecs and videoio behind media_api.h.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "media/media_api.h"

namespace lensvp::media {
namespace {

class CvVideoReader final : public VideoReader {
 public:
  explicit CvVideoReader(const std::string& path) : cap_(path) {}
  bool is_opened() const override { return cap_.isOpened(); }
  bool read(cv::Mat& frame) override { return cap_.read(frame); }
  void rewind() override { cap_.set(cv::CAP_PROP_POS_FRAMES, 0); }

 private:
  cv::VideoCapture cap_;
};

cv::Mat plugin_imread(const std::string& path, int flags) { return cv::imread(path, flags); }
bool plugin_imwrite(const std::string& path, const cv::Mat& image) { return cv::imwrite(path, image); }
bool plugin_imencode(const std::string& ext, const cv::Mat& image, std::vector<unsigned char>& bytes) {
  try {
    return cv::imencode(ext, image, bytes);
  } catch (const cv::Exception&) {
    return false;
  }
}
VideoReader* plugin_open_video(const std::string& path) { return new CvVideoReader(path); }

const PluginApi kApi{kPluginApiVersion, plugin_imread, plugin_imwrite, plugin_imencode, plugin_open_video};

}  // namespace
}  // namespace lensvp::media

extern "C" __attribute__((visibility("default"))) const lensvp::media::PluginApi* lensvp_media_plugin() {
  return &lensvp::media::kApi;
}
