#include "run_trace/frame_quality.h"

#include <algorithm>

#include "common/luma.h"
#include "core/mapping.h"

#include <opencv2/imgproc.hpp>

namespace lensvp::trace {

void QualityMeter::keep_input(int id, const std::uint8_t* bank, int width, int height, int channels) {
  cv::Mat view(height, width, CV_8UC(channels), const_cast<std::uint8_t*>(bank));
  if (kept_.size() == kKept) kept_.pop_front();
  cv::Mat copy = view.clone();
  if (grey_ && channels == 3)
    for (int y = 0; y < height; ++y) {
      auto* p = copy.ptr<std::uint8_t>(y);
      for (int x = 0; x < width; ++x, p += 3) p[0] = p[1] = p[2] = models::bt601_luma(p[0], p[1], p[2]);
    }
  kept_.push_back({id, copy});
}

std::optional<FrameQuality> QualityMeter::measure(int frame, int source, const cv::Mat& shown) {
  auto it = std::find_if(kept_.begin(), kept_.end(), [source](const Kept& k) { return k.id == source; });
  if (source < 0 || it == kept_.end()) return std::nullopt;
  if (ref_id_ != source || ref_k_ != lens_.k) {
    // core::reference_remap, with its mapping built once per k.
    const cv::Mat& in = it->image;
    if (map_k_ != lens_.k) {
      core::CorrectionConfig c = lens_;
      c.width = in.cols;
      c.height = in.rows;
      core::float_mapping(c, map_x_, map_y_);
      map_k_ = lens_.k;
    }
    const cv::Mat mx(in.rows, in.cols, CV_32F, map_x_.data()), my(in.rows, in.cols, CV_32F, map_y_.data());
    cv::remap(in, ref_, mx, my, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    ref_id_ = source;
    ref_k_ = lens_.k;
  }
  const core::Quality q = core::compare(shown, ref_);
  FrameQuality r{q.psnr_db, q.max_abs_error};
  if (!n_ || r.psnr_db < worst_psnr_) worst_psnr_ = r.psnr_db, worst_frame_ = frame;
  worst_err_ = std::max(worst_err_, r.max_abs_error);
  psnr_sum_ += r.psnr_db;
  ++n_;
  return r;
}

}  // namespace lensvp::trace
