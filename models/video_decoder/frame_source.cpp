#include "video_decoder/frame_source.h"

#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>  // IMREAD_COLOR only: the calls go through the media plugin
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <systemc>

#include "core/correction.h"

namespace lensvp::models {

cv::Rect capture_window(int width, int height) {
  if (width > kPalActiveWidth || height > kPalActiveHeight)
    throw std::invalid_argument("capture window larger than the PAL active area 720x576");
  return {(kPalActiveWidth - width) / 2, (kPalActiveHeight - height) / 2, width, height};
}

FrameSource::FrameSource(const std::string& spec, cv::Size raster, double display_aspect)
    : spec_(spec), raster_(raster), display_aspect_(display_aspect) {
  if (spec.empty() || spec == "@pattern") {
    description_ = "built-in test pattern (moving marker)";
    return;
  }
  if (const std::string problem = media::input_file_problem(spec); !problem.empty())
    throw std::invalid_argument("input '" + spec + "': " + problem);
  cv::Mat img = media::imread(spec, cv::IMREAD_COLOR);
  if (!img.empty()) {
    still_ = fit_to_raster(img);
    description_ = "image " + spec + " (" + std::to_string(img.cols) + "x" + std::to_string(img.rows) + ")";
    return;
  }
  video_ = media::open_video(spec);
  cv::Mat first;
  if (!video_->is_opened() || !video_->read(first) || first.empty())
    throw std::invalid_argument("input '" + spec + "': neither an image nor a video OpenCV can decode");
  // A one-frame clip is a still (its decoder may not seek back to frame 0).
  cv::Mat second;
  if (!video_->read(second) || second.empty()) {
    still_ = fit_to_raster(first);
    video_.reset();
    description_ = "video " + spec + " (" + std::to_string(first.cols) + "x" + std::to_string(first.rows) + ", one frame)";
    return;
  }
  video_->rewind();
  description_ = "video " + spec + " (" + std::to_string(first.cols) + "x" + std::to_string(first.rows) + ")";
}

cv::Mat FrameSource::fit_to_raster(const cv::Mat& picture) const {
  cv::Mat bgr;
  if (picture.channels() == 1) cv::cvtColor(picture, bgr, cv::COLOR_GRAY2BGR);
  else if (picture.channels() == 4) cv::cvtColor(picture, bgr, cv::COLOR_BGRA2BGR);
  else bgr = picture;
  // The raster's display aspect fills it; square-pixel pictures keep their shape.
  const double raster_aspect = display_aspect_, aspect = double(bgr.cols) / bgr.rows;
  int w = raster_.width, h = raster_.height;
  if (aspect > raster_aspect) h = std::max(1, int(std::lround(raster_.height * raster_aspect / aspect)));
  else w = std::max(1, int(std::lround(raster_.width * aspect / raster_aspect)));
  cv::Mat scaled;
  cv::resize(bgr, scaled, {w, h}, 0, 0, w < bgr.cols ? cv::INTER_AREA : cv::INTER_LINEAR);
  cv::Mat out(raster_, CV_8UC3, cv::Scalar::all(0));
  scaled.copyTo(out(cv::Rect((raster_.width - w) / 2, (raster_.height - h) / 2, w, h)));
  return out;
}

cv::Mat FrameSource::frame(int n) {
  if (!still_.empty()) return still_;
  if (!video_) {  // the pattern: the still part drawn once, the marker per frame
    if (pattern_.empty()) pattern_ = core::test_pattern_still(raster_.width, raster_.height);
    // The last frame's buffer again once nobody holds it (no new pages to fault in, no copy
    // of the frame): only the last marker is painted back from the still.
    if (frame_.empty() || frame_.u->refcount > 1) frame_ = pattern_.clone();
    else pattern_(marked_).copyTo(frame_(marked_));
    core::draw_frame_marker(frame_, n);
    marked_ = core::frame_marker_rect(frame_.size(), n);
    return frame_;
  }
  cv::Mat f;
  if (!video_->read(f) || f.empty()) {  // loop at the end
    video_->rewind();
    if (!video_->read(f) || f.empty())
      SC_REPORT_ERROR("lensvp/video_decoder", ("input '" + spec_ + "': the video stopped decoding after " +
                                               std::to_string(video_frames_read_) + " frames").c_str());
  }
  ++video_frames_read_;
  return fit_to_raster(f);
}

}  // namespace lensvp::models
