// Quality of displayed frames against the float reference (`lensvp run --quality`), plain C++:
// PSNR and largest absolute error of each displayed frame against core::reference_remap
// (cv::remap, INTER_LINEAR, on the exact mapping) of the input frame it shows — the measure
// `lensvp correct` prints for one image.  The input frames are snapshots of the frame-store
// bank taken when each input frame was complete (the bank is rewritten while it is shown).
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>
#include <opencv2/core.hpp>

#include "core/correction.h"

namespace lensvp::trace {

struct FrameQuality {
  double psnr_db = 0;  // cv::PSNR (361.2: identical)
  int max_abs_error = 0;
};

class QualityMeter {
 public:
  // lens: the exact mapping's parameters (k, centre, norm) for the displayed raster.
  // grey: the datapath takes the BT.601 luma of the input (common/luma.h) and shows it as
  // R = G = B; the reference is made from the same grey input.
  explicit QualityMeter(core::CorrectionConfig lens, bool grey = false) : lens_(lens), grey_(grey) {}
  // The lens of the frames from now on (a key press changed k).
  void set_k(double k) { lens_.k = k; }
  // Input frame `id` is complete: keep a copy (`bank` rows of row_bytes, width × height × C).
  void keep_input(int id, const std::uint8_t* bank, int width, int height, int channels);
  // Displayed frame `frame` against the reference of input frame `source`; none when that
  // input frame was never kept (nothing decoded yet).
  std::optional<FrameQuality> measure(int frame, int source, const cv::Mat& shown);

  // Over the frames measured.
  std::uint64_t frames() const { return n_; }
  double mean_psnr_db() const { return n_ ? psnr_sum_ / double(n_) : 0; }
  double worst_psnr_db() const { return worst_psnr_; }
  int worst_max_abs_error() const { return worst_err_; }
  int worst_frame() const { return worst_frame_; }

 private:
  struct Kept {
    int id;
    cv::Mat image;
  };
  static constexpr std::size_t kKept = 6;  // input frames an output frame may still show
  core::CorrectionConfig lens_;
  bool grey_;
  std::deque<Kept> kept_;
  int ref_id_ = -1;       // the reference computed last (input frames are shown 2-3 times)
  double ref_k_ = -1;
  cv::Mat ref_;
  // The exact mapping (core::float_mapping, as core::reference_remap builds it), kept per k.
  double map_k_ = -1;
  std::vector<float> map_x_, map_y_;
  std::uint64_t n_ = 0;
  double psnr_sum_ = 0, worst_psnr_ = 0;
  int worst_err_ = 0, worst_frame_ = -1;
};

}  // namespace lensvp::trace
