// What the camera shows the PAL decoder (plain C++, OpenCV): a built-in test pattern, an
// image file (the same picture every frame) or a video file (one video frame per PAL frame,
// looping at its end).  Any picture is fitted into the 720x576 active area the way a camera
// framing a scene would: scaled to fill the 4:3 raster, keeping the picture's display aspect
// (pillar- or letterboxed in black when it is not 4:3; PAL pixels are 16:15, so a 4:3
// picture fills 720x576 exactly).  Grey input is shown as colour with R = G = B.
// Other rasters (the 720p camera: 1280x720, square pixels, 16:9) pass their active size and
// display aspect; the fitting is the same.
// A video's frames are decoded and fitted `ahead` frames ahead on a worker thread (DecodeAhead)
// and handed over in order, so what frame() returns never depends on the threads' timing;
// ahead = 0 decodes in the caller's thread when asked (the same frames, one after the other).
#pragma once

#include "common/params.h"

#include <functional>
#include <memory>
#include <mutex>
#include <vector>
#include <opencv2/core.hpp>
#include <string>

#include "media/media.h"
#include "video_decoder/decode_ahead.h"

namespace lensvp::models {

constexpr int kPalActiveWidth = 720;
constexpr int kPalActiveHeight = 576;
// Video frames decoded ahead by default: enough to ride out a slow frame, ~1.2 MB each (PAL) or
// 2.7 MB (720p).
constexpr int kDefaultInputAhead = 3;
// A video whose first this many frames (or all of them, if fewer) are one and the same flat
// colour is reported as holding no picture (a warning): a header and zeros decodes so.
constexpr int kFlatFramesToWarn = 8;

class FrameSource {
 public:
  // The board's input: "<prefix>.file" (an image or video; "" or "@pattern": the built-in test
  // pattern) and "<prefix>.ahead" (video frames decoded ahead on a worker thread).
  static void declare_params(params::ParamTree& t, const std::string& prefix);
  // "" or "@pattern": the test pattern; else an image or a video file.  Throws
  // std::invalid_argument naming the file when it cannot be opened or decoded.
  // `ahead`: video frames decoded ahead on a worker thread (0: none, decoded in frame()).
  explicit FrameSource(const std::string& spec, cv::Size raster = {kPalActiveWidth, kPalActiveHeight},
                       double display_aspect = 4.0 / 3.0, int ahead = kDefaultInputAhead);
  // Tests: a video source reading `reader` (already open, at frame 0) instead of a file.
  FrameSource(std::unique_ptr<media::VideoReader> reader, const std::string& name, cv::Size raster,
              double display_aspect, int ahead);
  ~FrameSource();  // stops and joins the worker, if one runs

  // Input frame n as the camera delivers it: raster-sized (720x576 by default), 8-bit BGR (read
  // only: the pattern and a still image hand out the frame they keep).
  // A video ignores n: each call returns the clip's next frame (looping at its end), so a
  // dropped input frame (never asked for) does not advance the clip.  A clip that stops
  // decoding is an SC_REPORT_ERROR here, in the caller's thread.
  cv::Mat frame(int n);
  cv::Mat pal_frame(int n) { return frame(n); }
  cv::Size raster() const { return raster_; }
  std::string describe() const { return description_; }
  int ahead() const { return ahead_; }
  // A video decoded ahead: frames the caller waited for (the worker behind) and the wall time.
  int ahead_waits() const { return worker_ ? worker_->waits() : 0; }
  double ahead_waited_s() const { return worker_ ? worker_->waited_s() : 0.0; }
  bool is_video() const { return bool(video_); }

  // Tests: runs on the worker before it decodes the clip's k-th frame (to slow it down).
  // Set before the first frame(): the worker starts then.
  std::function<void(int k)> before_decode;

 private:
  void open_video();  // checks the clip (one frame: a still) and rewinds it
  cv::Mat fit_to_raster(const cv::Mat& picture) const;
  void fit_to_raster(const cv::Mat& picture, cv::Mat& out) const;  // into `out` (reallocated if not the raster)
  DecodedFrame decode_next();  // the clip's next frame, fitted (the worker's, or frame()'s when ahead_ = 0)

  std::string spec_, description_;
  cv::Size raster_;
  double display_aspect_;
  cv::Mat still_;    // image file, fitted once
  cv::Mat pattern_;  // the test pattern with the last frame's marker
  cv::Rect marker_;
  cv::Mat under_marker_;  // the still pixels under it
  std::unique_ptr<media::VideoReader> video_;  // loads the media plugin (videoio) only for a video
  int video_frames_read_ = 0;
  cv::Mat decoded_;  // the decoder's output, before fitting (the worker's, once it runs)
  // Buffers of frames handed out and let go, for the decoder to fit later frames into.
  cv::Mat handed_;  // the frame frame() returned last (the caller's thread only)
  std::mutex spare_mutex_;
  std::vector<cv::Mat> spare_;
  int ahead_ = 0;
  std::unique_ptr<DecodeAhead> worker_;  // started by the first frame() of a video when ahead_ > 0
};

// The capture window the decoder writes into the frame store: the centre of the PAL
// active area, width x height (640x480 for the VGA output: a 1:1 crop, no scaling).
cv::Rect capture_window(int width, int height);

}  // namespace lensvp::models
