#include "run_trace/frame_quality.h"

#include <algorithm>

namespace lensvp::trace {

void QualityMeter::keep_input(int id, const std::uint8_t* bank, int width, int height, int channels) {
  cv::Mat view(height, width, CV_8UC(channels), const_cast<std::uint8_t*>(bank));
  if (kept_.size() == kKept) kept_.pop_front();
  kept_.push_back({id, view.clone()});
}

std::optional<FrameQuality> QualityMeter::measure(int frame, int source, const cv::Mat& shown) {
  auto it = std::find_if(kept_.begin(), kept_.end(), [source](const Kept& k) { return k.id == source; });
  if (source < 0 || it == kept_.end()) return std::nullopt;
  if (ref_id_ != source || ref_k_ != lens_.k) {
    core::CorrectionConfig c = lens_;
    c.width = it->image.cols;
    c.height = it->image.rows;
    ref_ = core::reference_remap(it->image, c);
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
