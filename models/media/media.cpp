#include "media/media.h"

#include <climits>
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

}  // namespace

cv::Mat imread(const std::string& path, int flags) { return api().imread(path, flags); }

bool imwrite(const std::string& path, const cv::Mat& image) {
  const auto dot = path.rfind('.'), slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return false;
  std::vector<unsigned char> bytes;
  if (!api().imencode(path.substr(dot), image, bytes)) return false;
  fileio::write_file(path, bytes.data(), bytes.size());  // whole or not at all; throws on a failed write
  return true;
}

std::unique_ptr<VideoReader> open_video(const std::string& path) {
  return std::unique_ptr<VideoReader>(api().open_video(path));
}

bool plugin_loaded() { return g_api != nullptr; }

}  // namespace lensvp::media
