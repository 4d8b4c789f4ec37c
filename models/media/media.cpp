#include "media/media.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <sys/stat.h>
#include <cstdlib>
#include <dlfcn.h>
#include <mutex>
#include <stdexcept>
#include <unistd.h>
#include <vector>

#include "fileio/safe_file.h"
#include "media/media_api.h"

namespace lensvp::media {

namespace {

const PluginApi* g_api = nullptr;

std::vector<std::string> candidates() {
  std::vector<std::string> paths;
  if (const char* env = std::getenv("LENSVP_MEDIA_PLUGIN"); env && *env) paths.emplace_back(env);
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n > 0) {
    std::string exe(buf, std::size_t(n));
    paths.push_back(exe.substr(0, exe.rfind('/') + 1) + "liblensvp_media.so");
  }
#ifdef LENSVP_MEDIA_PLUGIN_PATH
  paths.emplace_back(LENSVP_MEDIA_PLUGIN_PATH);
#endif
  return paths;
}

const PluginApi& api() {
  static std::once_flag once;
  static std::string error;
  std::call_once(once, [] {
    // FFmpeg's log off (OpenCV reads this when its FFmpeg backend first starts): a video read
    // on a worker thread cannot catch stderr (leave_stderr_alone), so FFmpeg must stay quiet itself.
    ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);  // AV_LOG_QUIET
    for (const auto& path : candidates()) {
      void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!h) {
        if (access(path.c_str(), F_OK) == 0) error += " " + path + ": " + dlerror() + ";";
        continue;
      }
      using Entry = const PluginApi* (*)();
      auto entry = reinterpret_cast<Entry>(dlsym(h, LENSVP_MEDIA_PLUGIN_SYMBOL));
      const PluginApi* a = entry ? entry() : nullptr;
      if (a && a->version == kPluginApiVersion) {
        g_api = a;
        return;
      }
      error += " " + path + ": not a lensvp media plugin of this version;";
    }
  });
  if (!g_api)
    throw std::runtime_error("cannot load liblensvp_media.so (image and video files) —" +
                             (error.empty() ? std::string(" not found beside the executable; set LENSVP_MEDIA_PLUGIN") : error));
  return *g_api;
}

// The codecs' own chatter (libpng, libjpeg, FFmpeg, GStreamer, OpenCV's log) on stderr is
// caught while a plugin call runs — kept to be looked at (take()), or discarded — so that the
// user sees lensvp's one line about what happened instead.
class StderrCapture {
 public:
  explicit StderrCapture(bool keep) {
    std::fflush(stderr);
    saved_ = ::dup(STDERR_FILENO);
    sink_ = keep ? std::tmpfile() : std::fopen("/dev/null", "w");
    if (saved_ < 0 || !sink_ || ::dup2(::fileno(sink_), STDERR_FILENO) < 0) restore();
  }
  ~StderrCapture() { restore(); }
  // What was written meanwhile (at most 4 KiB), restoring stderr.
  std::string take() {
    std::string text;
    if (sink_ && saved_ >= 0) {
      std::fflush(stderr);
      char buf[4096];
      const off_t n = ::lseek(::fileno(sink_), 0, SEEK_CUR);
      if (n > 0 && ::pread(::fileno(sink_), buf, std::size_t(std::min<off_t>(n, sizeof buf)), 0) > 0)
        text.assign(buf, std::size_t(std::min<off_t>(n, sizeof buf)));
    }
    restore();
    return text;
  }

 private:
  void restore() {
    if (saved_ >= 0) {
      std::fflush(stderr);
      ::dup2(saved_, STDERR_FILENO);
      ::close(saved_);
      saved_ = -1;
    }
    if (sink_) std::fclose(sink_), sink_ = nullptr;
  }
  int saved_ = -1;
  std::FILE* sink_ = nullptr;
};

class QuietVideoReader final : public VideoReader {
 public:
  explicit QuietVideoReader(VideoReader* r) : r_(r) {}
  bool is_opened() const override { return r_->is_opened(); }
  bool read(cv::Mat& frame) override {
    if (!catch_) return r_->read(frame);
    StderrCapture quiet(false);
    return r_->read(frame);
  }
  void rewind() override {
    if (!catch_) return r_->rewind();
    StderrCapture quiet(false);
    r_->rewind();
  }
  void leave_stderr_alone() override { catch_ = false; }

 private:
  std::unique_ptr<VideoReader> r_;
  bool catch_ = true;
};

}  // namespace

std::string input_file_problem(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return errno == ENOENT ? "no such file" : std::strerror(errno);
  if (S_ISDIR(st.st_mode)) return "is a directory, not an image or video file";
  if (!S_ISREG(st.st_mode)) return "is not a regular file (an image or video file is needed)";
  if (st.st_size == 0) return "is empty";
  if (::access(path.c_str(), R_OK) != 0) return "is not readable";
  return "";
}

cv::Mat imread(const std::string& path, int flags) {
  const PluginApi& a = api();
  StderrCapture capture(true);
  cv::Mat img;
  try {
    img = a.imread(path, flags);
  } catch (const cv::Exception& e) {  // OpenCV's assertion text says nothing to a user
    capture.take();
    if (e.err.find("CV_IO_MAX_IMAGE_PIXELS") != std::string::npos)
      throw std::invalid_argument("'" + path +
                                  "': its header gives a larger image than OpenCV decodes (more than 2^30 pixels, "
                                  "CV_IO_MAX_IMAGE_PIXELS): a corrupt or hostile file");
    throw std::invalid_argument("'" + path + "' cannot be decoded (OpenCV: " + e.err + ")");
  }
  const std::string said = capture.take();
  // libjpeg decodes what it has of a truncated file and says so: refuse that picture.
  if (!img.empty() && (said.find("Premature end") != std::string::npos || said.find("Corrupt JPEG") != std::string::npos))
    throw std::invalid_argument("'" + path + "' is incomplete or corrupt (the JPEG decoder: " +
                                said.substr(0, said.find_first_of("\r\n")) + ")");
  return img;
}

bool imwrite(const std::string& path, const cv::Mat& image) {
  const auto dot = path.rfind('.'), slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return false;
  std::vector<unsigned char> bytes;
  if (!api().imencode(path.substr(dot), image, bytes)) return false;
  fileio::write_file(path, bytes.data(), bytes.size());  // whole or not at all; throws on a failed write
  return true;
}

std::unique_ptr<VideoReader> open_video(const std::string& path) {
  const PluginApi& a = api();
  StderrCapture quiet(false);
  return std::make_unique<QuietVideoReader>(a.open_video(path));
}

bool plugin_loaded() { return g_api != nullptr; }

}  // namespace lensvp::media
