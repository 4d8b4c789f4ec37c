// The fine resampling unit of Přibyl & Zemčík (2010): the displacement mesh drives a vertical
// then a horizontal FIR resampler (eq. 3), on 16-bit samples in integer arithmetic.
//
// Positions: the running displacement D (s5.16) becomes q = round(D·P) in 1/P px (round half
// up: q = (D·P + 2^15) >> 16), integer part floor(q/P), phase q mod P; a fraction rounding up
// to 1 carries into the integer part.
// Vertical unit: output row y, column c: the intermediate sample at column c filters input
//   column c at rows y + ip(dy(c,y)) + first_tap(p) + k, k < taps, with phase p of dy(c,y).
// Horizontal unit: out[x] filters the intermediate row at columns x + ip(dx(x,y)) + first_tap + k.
// Each filter: acc = sum(coeff·sample) in 32-bit signed (Q1.14 · u16), out = (acc + 2^13) >> 14
// clamped to [0, 65535].  Rows and columns outside the image are the border ones (replicated).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "resampler_core/fine_resampler_simd.h"
#include "resampler_core/fir_bank.h"
#include "resampler_core/mesh.h"

namespace lensvp::resampler {

struct ResamplerConfig {
  int line_buffer_lines = 31;  // input lines the line buffer holds (paper: 2 x 12 px + 7 taps)
};

// 8-bit video in the 16-bit datapath (the paper's pixel format): in as v << 8, out rounded,
// min(255, (s + 128) >> 8).  n samples, in SIMD (fine_resampler_simd.h); the _reference forms
// are the same arithmetic one sample at a time.
void widen_8_to_16(const std::uint8_t* in, std::uint16_t* out, std::size_t n);
void narrow_16_to_8(const std::uint16_t* in, std::uint8_t* out, std::size_t n);
inline void widen_8_to_16_reference(const std::uint8_t* in, std::uint16_t* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<std::uint16_t>(in[i] << 8);
}
inline void narrow_16_to_8_reference(const std::uint16_t* in, std::uint8_t* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<std::uint8_t>(std::min(255, (int(in[i]) + 128) >> 8));
}

class FineResampler {
 public:
  // Throws std::invalid_argument if the mesh's vertical displacement does not fit the line
  // buffer; the message says the depth the mesh would need (2 * max|dy| + taps).
  FineResampler(DisplacementMesh mesh, FirBank bank, ResamplerConfig cfg = {});

  int width() const { return mesh_.width; }
  int height() const { return mesh_.height; }
  const DisplacementMesh& mesh() const { return mesh_; }
  const FirBank& bank() const { return bank_; }
  const ResamplerConfig& config() const { return cfg_; }

  int lines_needed() const { return lines_needed_; }  // 2 * reach + taps
  int max_row_reach() const { return reach_; }          // max |row offset of a filter's centre tap|
  // Smallest and largest step of the horizontal filter's window from one output pixel to the
  // next along a row (the samples the horizontal unit's shift register must take a pixel).
  std::pair<int, int> horizontal_steps() const { return {min_hstep_, max_hstep_}; }
  std::pair<int, int> input_rows(int y) const;          // input rows [first, last] row y reads (clamped)

  // Vertical unit: the intermediate row of output row y, one sample per input column.
  // src_row(r) gives input row r (16-bit samples) for r in input_rows(y).
  void vertical_row(int y, const std::function<const std::uint16_t*(int)>& src_row, std::uint16_t* vert) const;
  // The same from a table of row pointers: rows[r - input_rows(y).first] is input row r; samples
  // of `channels` interleaved channels (vert likewise), each channel filtered independently.
  void vertical_row(int y, const std::uint16_t* const* rows, std::uint16_t* vert, int channels = 1) const;
  // Horizontal unit: output row y from the intermediate row.
  void horizontal_row(int y, const std::uint16_t* vert, std::uint16_t* out) const;
  void horizontal_row(int y, const std::uint16_t* vert, std::uint16_t* out, int channels) const;
  // The same units one sample at a time in 32-bit arithmetic: the reference the SIMD paths
  // (taken when simd()) must equal bit for bit.
  void vertical_row_reference(int y, const std::uint16_t* const* rows, std::uint16_t* vert, int channels = 1) const;
  void horizontal_row_reference(int y, const std::uint16_t* vert, std::uint16_t* out, int channels = 1) const;
  // Whether the row units run in SIMD: the bank's 16-bit form exists (taps <= 16, every
  // coefficient an int16, no partial sum beyond int32).
  bool simd() const { return simd_; }

  // Whole frame, per channel: CV_8UC1/CV_8UC3 or CV_16UC1/CV_16UC3 in, same type out.  8-bit
  // samples enter the datapath by widen_8_to_16 and leave by narrow_16_to_8.
  cv::Mat process(const cv::Mat& in) const;

 private:
  using VerticalRun = simd::VerticalRun;  // columns [begin, end) share one row offset and phase
  DisplacementMesh mesh_;
  FirBank bank_;
  ResamplerConfig cfg_;
  int reach_ = 0, lines_needed_ = 0;
  int min_hstep_ = 0, max_hstep_ = 0;
  std::vector<std::vector<VerticalRun>> vruns_;   // per output row
  std::vector<std::pair<int, int>> vrun_rows_;    // per output row: least and greatest first_row of its runs
  std::vector<std::int32_t> hstart_;              // per output pixel: first tap column, unclamped
  std::vector<std::uint8_t> hphase_;              // per output pixel: phase (phases <= 256)
  std::vector<std::pair<int, int>> rows_;         // per row: input_rows
  // The 16-bit form of the bank for the SIMD paths (same bits as the 32-bit loops).
  bool simd_ = false;
  std::vector<std::int16_t> coef16_;              // phases x 8 or 16, zero-padded
  std::vector<std::int32_t> pairs_;               // the same, two taps to an int32 (low half: the even tap)
  std::vector<std::int32_t> bias_;                // per phase: 32768 * sum(c) + rounding
  bool uniform_bias_ = false;
  simd::Bank16 bank16() const;  // views of the vectors above (built per call: copies stay valid)
  void prepare_simd();
};

// The position arithmetic: D (s5.16) -> integer part and phase of P.
inline void split_position(std::int32_t d, int phases, int& ip, int& phase) {
  const std::int64_t q = (std::int64_t(d) * phases + (1 << 15)) >> 16;
  const std::int64_t i = q >= 0 ? q / phases : -((-q + phases - 1) / phases);
  ip = int(i);
  phase = int(q - i * phases);
}

}  // namespace lensvp::resampler
