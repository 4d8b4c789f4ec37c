// The table of functions liblensvp_media.so exports (media.cpp loads it, media_plugin.cpp fills it).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "media/media.h"

namespace lensvp::media {

struct PluginApi {
  int version;  // kPluginApiVersion
  cv::Mat (*imread)(const std::string& path, int flags);
  bool (*imwrite)(const std::string& path, const cv::Mat& image);
  // cv::imencode (ext: ".png"); false for an extension OpenCV cannot write
  bool (*imencode)(const std::string& ext, const cv::Mat& image, std::vector<unsigned char>& bytes);
  VideoReader* (*open_video)(const std::string& path);
};
constexpr int kPluginApiVersion = 2;

}  // namespace lensvp::media

// extern "C" const lensvp::media::PluginApi* lensvp_media_plugin();
#define LENSVP_MEDIA_PLUGIN_SYMBOL "lensvp_media_plugin"
