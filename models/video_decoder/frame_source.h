// What the camera shows the PAL decoder (plain C++, OpenCV): a built-in test pattern, an
// image file (the same picture every frame) or a video file (one video frame per PAL frame,
// looping at its end).  Any picture is fitted into the 720x576 active area the way a camera
// framing a scene would: scaled to fill the 4:3 raster, keeping the picture's display aspect
// (pillar- or letterboxed in black when it is not 4:3; PAL pixels are 16:15, so a 4:3
// picture fills 720x576 exactly).  Grey input is shown as colour with R = G = B.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>

namespace lensvp::models {

constexpr int kPalActiveWidth = 720;
constexpr int kPalActiveHeight = 576;

class FrameSource {
 public:
  // "" or "@pattern": the test pattern; else an image or a video file.  Throws
  // std::invalid_argument naming the file when it cannot be opened or decoded.
  explicit FrameSource(const std::string& spec);

  // Input frame n as the decoder digitises it: 720x576, 8-bit BGR.
  cv::Mat pal_frame(int n);
  std::string describe() const { return description_; }

 private:
  cv::Mat fit_to_pal(const cv::Mat& picture) const;

  std::string spec_, description_;
  cv::Mat still_;    // image file, fitted once
  cv::Mat pattern_;  // the test pattern's still part
  std::unique_ptr<cv::VideoCapture> video_;
  int video_frames_read_ = 0;
};

// The capture window the decoder writes into the frame store: the centre of the PAL
// active area, width x height (640x480 for the VGA output: a 1:1 crop, no scaling).
cv::Rect capture_window(int width, int height);

}  // namespace lensvp::models
