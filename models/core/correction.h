// Whole-image correction with the bit-accurate core, its float reference and metrics.
#pragma once

#include <opencv2/core.hpp>

#include "interpolator.h"
#include "magnification.h"
#include "mapping.h"

namespace lensvp::core {

// Frame-buffer reader over a cv::Mat (8-bit, C channels).
template <int C>
struct MatReader {
  const cv::Mat* img;
  const std::uint8_t* operator()(int x, int y) const { return img->ptr<std::uint8_t>(y) + x * C; }
};

struct CorrectionResult {
  cv::Mat image;
  InterpCounters counters;
};

// Corrects `in` (CV_8UC1 or CV_8UC3; its size overrides cfg.width/height) frame-wise as the
// hardware does: begin_frame, prime with row 0, then every scanline.
CorrectionResult correct_image(const cv::Mat& in, CorrectionConfig cfg, InterpVariant variant,
                               const MagnificationLut& lut);

// cv::remap with INTER_LINEAR and BORDER_REPLICATE on the exact float mapping (same
// rounded centre), the quality reference.
cv::Mat reference_remap(const cv::Mat& in, CorrectionConfig cfg);

struct Quality {
  double psnr_db;        // cv::PSNR: 361.2 dB (OpenCV's cap) when identical
  int max_abs_error;
};
Quality compare(const cv::Mat& a, const cv::Mat& b);

// Barrel-distorts an undistorted image with the forward model r_u = r_d(1 + k r_d²) (same
// normalisation), so that correcting the result with the same k gives the original back.
cv::Mat barrel_distort(const cv::Mat& undistorted, CorrectionConfig cfg);

// Built-in input: a grid of lines over colour bars, with a ramp, W × H, 1 or 3 channels.
cv::Mat test_pattern(int width, int height, int channels, int frame_index = 0);
// Its parts: the still colour picture, and the moving marker of a frame (a red bar through the
// middle rows, moving right 7 px a frame, always inside a centred capture window).
cv::Mat test_pattern_still(int width, int height);
void draw_frame_marker(cv::Mat& img, int frame_index);
// The pixels draw_frame_marker paints (clipped to the image).
cv::Rect frame_marker_rect(cv::Size size, int frame_index);

}  // namespace lensvp::core
