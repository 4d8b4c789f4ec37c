// The fine resampler's row units and 8/16-bit conversions in SIMD (Google Highway, one source
// compiled for every x86 target from SSSE3 to AVX-512 plus Highway's portable EMU128 baseline,
// chosen at run time).  Same bits as the scalar loops of fine_resampler.cpp: the arithmetic is
// the documented integer arithmetic, only done on many samples at once (README.md, "SIMD").
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace lensvp::resampler::simd {

// Columns [begin, end) of an output row that share one window of input rows and one phase.
struct VerticalRun {
  int begin, end;
  int first_row;  // first input row of the window, unclamped, absolute
  int phase;
};

// The 16-bit form of a FIR bank: every coefficient fits int16 and no partial sum of the
// flipped-sample form leaves int32 (FineResampler::prepare_simd decides).
struct Bank16 {
  int taps = 0;                      // the bank's taps
  int width = 0;                     // taps padded to 8 or 16: one or two 8-sample blocks
  int frac_bits = 14;
  const std::int16_t* coef = nullptr;    // phases x width, zero-padded
  const std::int32_t* pairs = nullptr;   // phases x width/2: coefficients 2j, 2j+1 as int16 pairs
  const std::int32_t* bias = nullptr;    // per phase: 32768 * sum(c) + rounding
  bool uniform_bias = false;             // every phase's bias equal (every phase sums alike)
  const std::int32_t* coef32 = nullptr;  // the bank itself (phases x taps), for the scalar pixels
};

// The vertical unit's output row: runs left to right, rows[r - first] input row r for r in
// [first, last] (the rows the windows read, clamped to [0, last_row]), `total` samples a row
// (width x channels); [lo, hi] the runs' first_row from least to greatest (the row's, found
// once for every frame).  Both units return false, having
// done nothing, where the scalar loops are the better form (the one-lane SCALAR target; the
// horizontal unit on other than 1 or 3 channels).
bool vertical_row(const VerticalRun* runs, std::size_t nruns, int lo, int hi, const std::uint16_t* const* rows,
                  int first, int last, int last_row, int channels, int total, const Bank16& bank, std::uint16_t* vert);
// The horizontal unit's output row of `width` pixels of `channels` (1 or 3) interleaved samples:
// start[x] the first tap column (unclamped), phase[x] its phase.
bool horizontal_row(const std::uint16_t* vert, int width, int channels, const std::int32_t* start,
                    const std::uint8_t* phase, const Bank16& bank, std::uint16_t* out);
void widen_8_to_16(const std::uint8_t* in, std::uint16_t* out, std::size_t n);
void narrow_16_to_8(const std::uint16_t* in, std::uint8_t* out, std::size_t n);

// Tests and benchmarks: the targets compiled into this build that this CPU runs (Highway's
// bits, best first), their names, and which target the dispatch picks now.
std::vector<std::int64_t> targets();
std::string target_name(std::int64_t target);
std::string dispatched_target();
// Restricts the dispatch to `target` (0: every target the CPU supports again).
void force_target(std::int64_t target);

namespace scalar {
// The arithmetic itself, one sample at a time (the reference the SIMD code must equal).
inline std::uint16_t round_clamp(std::int32_t acc, int frac_bits) {
  const std::int32_t v = (acc + (1 << (frac_bits - 1))) >> frac_bits;
  return static_cast<std::uint16_t>(v < 0 ? 0 : (v > 65535 ? 65535 : v));
}
// Output pixel x of a horizontal row (any window: the border column is replicated).
inline void horizontal_pixel(const std::uint16_t* vert, int width, int channels, int s, const std::int32_t* h,
                             int taps, int frac_bits, std::uint16_t* out) {
  const int last = width - 1;
  for (int ch = 0; ch < channels; ++ch) {
    std::int32_t acc = 0;
    for (int k = 0; k < taps; ++k)
      acc += h[k] * std::int32_t(vert[std::ptrdiff_t(std::clamp(s + k, 0, last)) * channels + ch]);
    out[ch] = round_clamp(acc, frac_bits);
  }
}
inline void vertical_samples(const std::uint16_t* const* win, const std::int32_t* h, int taps, int frac_bits, int n,
                             std::uint16_t* out) {
  for (int c = 0; c < n; ++c) {
    std::int32_t acc = 0;
    for (int k = 0; k < taps; ++k) acc += h[k] * std::int32_t(win[k][c]);
    out[c] = round_clamp(acc, frac_bits);
  }
}
}  // namespace scalar

}  // namespace lensvp::resampler::simd
