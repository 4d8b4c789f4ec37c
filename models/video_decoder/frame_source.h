// What the camera shows the PAL decoder (plain C++, OpenCV): a built-in test pattern, an
// image file (the same picture every frame) or a video file (one video frame per PAL frame,
// looping at its end).  Any picture is fitted into the 720x576 active area the way a camera
// framing a scene would: scaled to fill the 4:3 raster, keeping the picture's display aspect
// (pillar- or letterboxed in black when it is not 4:3; PAL pixels are 16:15, so a 4:3
// picture fills 720x576 exactly).  Grey input is shown as colour with R = G = B.
// Other rasters (the 720p camera: 1280x720, square pixels, 16:9) pass their active size and
// display aspect; the fitting is the same.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "media/media.h"

namespace lensvp::models {

constexpr int kPalActiveWidth = 720;
constexpr int kPalActiveHeight = 576;

class FrameSource {
 public:
  // "" or "@pattern": the test pattern; else an image or a video file.  Throws
  // std::invalid_argument naming the file when it cannot be opened or decoded.
  explicit FrameSource(const std::string& spec, cv::Size raster = {kPalActiveWidth, kPalActiveHeight},
                       double display_aspect = 4.0 / 3.0);

  // Input frame n as the camera delivers it: raster-sized (720x576 by default), 8-bit BGR.
  // Read it only: the test pattern's buffer is reused for the next frame once the caller
  // lets it go (a caller that keeps it gets a new buffer next time).
  cv::Mat frame(int n);
  cv::Mat pal_frame(int n) { return frame(n); }
  cv::Size raster() const { return raster_; }
  std::string describe() const { return description_; }

 private:
  cv::Mat fit_to_raster(const cv::Mat& picture) const;

  std::string spec_, description_;
  cv::Size raster_;
  double display_aspect_;
  cv::Mat still_;    // image file, fitted once
  cv::Mat pattern_;  // the test pattern's still part
  cv::Mat frame_;    // the pattern's last frame (reused when the caller has let it go)
  cv::Rect marked_;  // its marker
  std::unique_ptr<media::VideoReader> video_;  // loads the media plugin (videoio) only for a video
  int video_frames_read_ = 0;
};

// The capture window the decoder writes into the frame store: the centre of the PAL
// active area, width x height (640x480 for the VGA output: a 1:1 crop, no scaling).
cv::Rect capture_window(int width, int height);

}  // namespace lensvp::models
