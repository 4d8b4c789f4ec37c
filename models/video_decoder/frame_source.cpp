#include "video_decoder/frame_source.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>  // IMREAD_COLOR only: the calls go through the media plugin
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <systemc>

#include "core/correction.h"

namespace lensvp::models {
namespace {

// True when every pixel of `f` is the same: its channels in `colour`.
bool flat_colour(const cv::Mat& f, cv::Scalar& colour) {
  if (f.empty()) return false;
  std::vector<cv::Mat> channels;
  cv::split(f, channels);
  for (std::size_t i = 0; i < channels.size() && i < 4; ++i) {
    double lo, hi;
    cv::minMaxLoc(channels[i], &lo, &hi);
    if (lo != hi) return false;
    colour[int(i)] = lo;
  }
  return true;
}

}  // namespace

cv::Rect capture_window(int width, int height) {
  if (width > kPalActiveWidth || height > kPalActiveHeight)
    throw std::invalid_argument("capture window larger than the PAL active area 720x576");
  return {(kPalActiveWidth - width) / 2, (kPalActiveHeight - height) / 2, width, height};
}

FrameSource::FrameSource(const std::string& spec, cv::Size raster, double display_aspect, int ahead)
    : spec_(spec), raster_(raster), display_aspect_(display_aspect), ahead_(ahead) {
  if (ahead < 0) throw std::invalid_argument("input frames decoded ahead: " + std::to_string(ahead) + " (0 or more)");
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
  open_video();
}

FrameSource::FrameSource(std::unique_ptr<media::VideoReader> reader, const std::string& name, cv::Size raster,
                         double display_aspect, int ahead)
    : spec_(name), raster_(raster), display_aspect_(display_aspect), video_(std::move(reader)), ahead_(ahead) {
  if (ahead < 0) throw std::invalid_argument("input frames decoded ahead: " + std::to_string(ahead) + " (0 or more)");
  open_video();
}

FrameSource::~FrameSource() { worker_.reset(); }

void FrameSource::open_video() {
  const std::string& spec = spec_;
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
  // A file of empty frames (a header and zeros, say) decodes to frames of one colour, and
  // every frame of the run would show nothing: say so.
  int flat = 0;  // frames from the first on, all of `colour`
  bool clip_ended = false;
  cv::Scalar colour;
  if (flat_colour(first, colour)) {
    cv::Scalar c;
    for (cv::Mat f = second; ++flat < kFlatFramesToWarn && flat_colour(f, c) && c == colour;) {
      if (!video_->read(f) || f.empty()) {
        clip_ended = ++flat < kFlatFramesToWarn;
        break;
      }
    }
  }
  video_->rewind();
  description_ = "video " + spec + " (" + std::to_string(first.cols) + "x" + std::to_string(first.rows) + ")";
  if (flat >= kFlatFramesToWarn || clip_ended) {
    std::string rgb;
    for (int i = std::min(first.channels(), 3) - 1; i >= 0; --i)
      rgb += std::to_string(int(colour[i])) + (i ? "," : "");
    const std::string which = clip_ended ? "all " + std::to_string(flat) + " of its frames are"
                                         : "its first " + std::to_string(flat) + " frames are all";
    description_ += ", " + which + " one colour";
    SC_REPORT_WARNING("lensvp/video_decoder",
                      ("input '" + spec + "': " + which + " one colour (" +
                       (first.channels() >= 3 ? "R,G,B " : "grey ") + rgb +
                       "): the file holds no picture, or is damaged")
                          .c_str());
  }
}

void FrameSource::fit_to_raster(const cv::Mat& picture, cv::Mat& out) const {
  cv::Mat bgr;
  if (picture.channels() == 1) cv::cvtColor(picture, bgr, cv::COLOR_GRAY2BGR);
  else if (picture.channels() == 4) cv::cvtColor(picture, bgr, cv::COLOR_BGRA2BGR);
  else bgr = picture;
  // The raster's display aspect fills it; square-pixel pictures keep their shape.
  const double raster_aspect = display_aspect_, aspect = double(bgr.cols) / bgr.rows;
  int w = raster_.width, h = raster_.height;
  if (aspect > raster_aspect) h = std::max(1, int(std::lround(raster_.height * raster_aspect / aspect)));
  else w = std::max(1, int(std::lround(raster_.width * aspect / raster_aspect)));
  // Scaled straight into its place in the raster; only the bars around it are cleared.
  if (out.size() != raster_ || out.type() != CV_8UC3) out.create(raster_, CV_8UC3);
  const cv::Rect place((raster_.width - w) / 2, (raster_.height - h) / 2, w, h);
  cv::Mat dst = out(place);
  const std::uint8_t* const at = dst.data;
  cv::resize(bgr, dst, {w, h}, 0, 0, w < bgr.cols ? cv::INTER_AREA : cv::INTER_LINEAR);
  CV_Assert(dst.data == at);  // written in place
  out(cv::Rect(0, 0, raster_.width, place.y)).setTo(cv::Scalar::all(0));
  out(cv::Rect(0, place.y + h, raster_.width, raster_.height - place.y - h)).setTo(cv::Scalar::all(0));
  out(cv::Rect(0, place.y, place.x, h)).setTo(cv::Scalar::all(0));
  out(cv::Rect(place.x + w, place.y, raster_.width - place.x - w, h)).setTo(cv::Scalar::all(0));
}

cv::Mat FrameSource::fit_to_raster(const cv::Mat& picture) const {
  cv::Mat out;
  fit_to_raster(picture, out);
  return out;
}

DecodedFrame FrameSource::decode_next() {
  if (before_decode) before_decode(video_frames_read_);
  DecodedFrame d;
  cv::Mat& f = decoded_;  // (the decoder writes into the same buffer every frame)
  if (!video_->read(f) || f.empty()) {  // loop at the end
    video_->rewind();
    if (!video_->read(f) || f.empty())
      d.stopped = "input '" + spec_ + "': the video stopped decoding after " + std::to_string(video_frames_read_) +
                  " frames";
  }
  ++video_frames_read_;
  if (d.stopped.empty()) {
    {
      std::lock_guard<std::mutex> lock(spare_mutex_);
      if (!spare_.empty()) d.picture = std::move(spare_.back()), spare_.pop_back();
    }
    fit_to_raster(f, d.picture);
  }
  return d;
}

cv::Mat FrameSource::frame(int n) {
  if (!still_.empty()) return still_;
  if (!video_) {  // the pattern: the still part drawn once, the marker per frame
    // One frame kept with the last marker and the still pixels under it: the marker moves
    // there (the pixels put back, the new ones kept, the marker drawn), unless the last frame
    // handed out is still held, which is then left as it was (copied first).
    if (pattern_.empty()) {
      pattern_ = core::test_pattern_still(raster_.width, raster_.height);
    } else {
      if (pattern_.u && pattern_.u->refcount > 1) pattern_ = pattern_.clone();
      under_marker_.copyTo(pattern_(marker_));
    }
    marker_ = core::frame_marker_rect(pattern_.size(), n);
    pattern_(marker_).copyTo(under_marker_);
    core::draw_frame_marker(pattern_, n);
    return pattern_;
  }
  DecodedFrame d;
  if (ahead_ > 0) {
    if (!worker_) {
      video_->leave_stderr_alone();  // the worker's reads must not redirect the process's stderr
      worker_ = std::make_unique<DecodeAhead>([this] { return decode_next(); }, ahead_);
    }
    d = worker_->take();
    if (d.failure) std::rethrow_exception(d.failure);
  } else {
    d = decode_next();
  }
  if (!d.stopped.empty()) {
    SC_REPORT_ERROR("lensvp/video_decoder", d.stopped.c_str());
    throw std::runtime_error(d.stopped);  // (when SC_ERROR is configured not to throw)
  }
  // The frame handed out last time goes back to the decoder for a later frame when nobody
  // else holds it any more (the caller has let it go: no page faults for a new buffer).
  if (handed_.u && handed_.u->refcount == 1) {
    std::lock_guard<std::mutex> lock(spare_mutex_);
    spare_.push_back(std::move(handed_));
  }
  handed_ = d.picture;
  return d.picture;
}

void FrameSource::declare_params(params::ParamTree& t, const std::string& prefix) {
  t.text(prefix + ".file", "", "image or video file (\"\": the built-in test pattern)").is_path = true;
  t.integer(prefix + ".ahead", 0, 64, kDefaultInputAhead, "frames",
            "video input: frames decoded and fitted ahead on a worker thread (0: in the simulation thread; the "
            "frames are the same)");
}

}  // namespace lensvp::models
