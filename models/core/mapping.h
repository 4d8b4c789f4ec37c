// Inverse mapping of the 2003 paper's 5-stage distortion pipeline: output (undistorted)
// raster position -> distorted input coordinate, in the hardware's fixed point.
//
// Geometry and normalisation
//   Output and input images are W × H.  The centre of distortion (cx, cy) is held in half
//   pixels (Q.1): a user centre is rounded to the nearest 0.5 px, so the image centre
//   ((W-1)/2, (H-1)/2) is exact for both even and odd sizes.
//   Coordinates relative to the centre, x_u = x - cx, are Q.1 integers x_u2 = 2x - cx2.
//   r_u² is normalised so that it is 1 at radius R:
//     Normalisation::corner  R = half the image diagonal, sqrt(W² + H²)/2   (default):
//                            r_u² <= 1 over the whole image for a centred centre.
//     Normalisation::edge    R = W/2, the left/right edge midpoint: r_u² reaches
//                            1 + (H/W)² at the corners.
//
// Stages (one output pixel per clock; all integer):
//   1  x_u2² by the incremental square (a+2)² = a² + 4a + 4 along the scanline
//      (y_u2² likewise once per line), Q.2 (quarter-pixel² units)
//   2  r2q = x_u2² + y_u2²;  r2n = (r2q · norm) >> norm_shift          r_u² as Q0.16
//   3  s = (r2n · k) >> 16                                              k·r_u² as Q0.16
//   4  M = LUT(s) with linear interpolation                             Q1.17
//   5  x_d = cx + x_u·M: (cx2 << (F-1)) + floor(x_u2 · M >> (18 - F))    Q.F, then clamped
//      to [0, (W-1)·2^F] (the border pixel is replicated), y_d likewise.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "magnification.h"

namespace lensvp::core {

enum class Normalisation { corner, edge };

const char* to_string(Normalisation n);
Normalisation normalisation_from_string(const std::string& s);  // "corner" | "edge"

// Largest image side the mapping takes (the coordinate registers' range).
constexpr int kMaxDimension = 8192;

// What a user configures.
struct CorrectionConfig {
  int width = 640;
  int height = 480;
  double k = 0.2;          // normalised distortion parameter, k >= 0 (barrel)
  double centre_x = -1;    // centre of distortion in pixels; < 0 means the image centre
  double centre_y = -1;
  Normalisation norm = Normalisation::corner;
  int frac_bits = 8;       // fraction bits F of the distorted coordinates, 1..10

  double cx() const { return centre_x < 0 ? (width - 1) / 2.0 : centre_x; }
  double cy() const { return centre_y < 0 ? (height - 1) / 2.0 : centre_y; }
};

// A distorted coordinate, Q.F in both axes.
struct Coord {
  std::int32_t x;
  std::int32_t y;
};

// What the hardware holds in its registers: every quantity in fixed point.
struct PipelineParams {
  int width = 0, height = 0;
  std::int32_t cx2 = 0, cy2 = 0;  // centre, Q.1 (half pixels)
  std::uint32_t k_q16 = 0;        // k, Q16.16 (unsigned; 0 <= k < 65536)
  std::uint32_t norm = 0;         // 1/R² scale: r2n = (r2q * norm) >> norm_shift
  int norm_shift = 0;
  int frac_bits = 8;              // F

  // Largest s = k·r_u² (Q0.16) the raster reaches (at one of its corners) and where.
  std::uint64_t max_kr2_q16() const;
};

// Validates and converts a user configuration.  Throws std::invalid_argument with a message
// naming the value, where it goes wrong and what is allowed (RangeError when k·r_u² leaves
// the LUT's [0, 1)).
PipelineParams make_pipeline_params(const CorrectionConfig& cfg);

// The normalisation constant R² in Q.2 units ((2R)²): W² + H² (corner) or W² (edge).
std::uint64_t norm_radius2_q2(int width, int height, Normalisation n);

// Incremental squares along a scanline: out[i] = (a0 + step·i)² computed with additions
// only, (a + step)² = a² + 2·step·a + step².
void incremental_squares(std::int64_t a0, std::int64_t step, int n, std::int64_t* out);

// The 5-stage pipeline as a function of the scan position.  `lut` is the 256-word table
// wherever it lives (core table, or a block-RAM model's storage).
class DistortionPipeline {
 public:
  DistortionPipeline(const PipelineParams& p, const std::uint16_t* lut) : p_(p), lut_(lut) {}

  // Distorted coordinates for output scanline y, pixels 0..W-1 (stage 1 runs incrementally).
  void scanline(int y, Coord* out) const;
  // The whole frame, row-major (W·H coordinates).
  std::vector<Coord> frame() const;

  const PipelineParams& params() const { return p_; }

  static constexpr int kStages = 5;  // latency in clocks from scan position to coordinate

 private:
  PipelineParams p_;
  const std::uint16_t* lut_;
};

// The same mapping in double with the exact M (no LUT, no quantisation): the float
// reference.  Writes map_x/map_y in pixels, row-major W·H.
void float_mapping(const CorrectionConfig& cfg, std::vector<float>& map_x, std::vector<float>& map_y);

}  // namespace lensvp::core
