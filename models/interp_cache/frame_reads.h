// Where a line's frame-buffer reads go, for a frame store whose timing depends on the address
// (kind ddr: a DRAM's rows, banks and bursts).  The core counts a line's reads and schedules
// its pixels (core::LineTiming) but does not list each read's pixel, so the reads are placed by
// the variants' rule, from each output pixel's integer neighbourhood (x0, y0) .. (x0+1, y0+1):
//   - `per` = reads / width reads a pixel (at most 4), the rest (`lead`: the line-start loads of
//     cache1, the look-ahead's lead of cache2) are pixel 0's neighbourhood, in the line's first
//     clocks;
//   - a pixel's reads take its corners in the order bottom-right (the one read of cache1: the
//     pixel written back to the row cache, 2004 §4), top-right, bottom-left, top-left (four
//     takes all four), ending at the pixel's own clock (one read a clock);
//   - fewer reads than pixels (cache2 when several pixels share a neighbourhood): read k goes
//     to pixel k·width/reads.
// The reads are given in clock order (the order the reader issues them).
// The count and the clocks are the model's; only which corner each read fetches is the rule's.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/lookahead_interpolator.h"
#include "core/mapping.h"
#include "frame_store/dram_banks.h"

namespace lensvp::models {

// The `reads` reads of a line of `width` coordinates (frac_bits fraction bits) into a
// width x height frame of `pixel_bytes` a pixel: bank offsets and clocks from the line's start.
inline void place_line_reads(const core::Coord* coords, int width, int height, int frac_bits, int pixel_bytes,
                             std::uint64_t reads, const core::LineTiming& lt, std::vector<DramBanks::PixelRead>& out) {
  out.clear();
  if (reads == 0 || width <= 0) return;
  auto corner = [&](int p, int c) {  // c: 0 bottom-right, 1 top-right, 2 bottom-left, 3 top-left
    const int x0 = std::clamp(coords[p].x >> frac_bits, 0, width - 1);
    const int y0 = std::clamp(coords[p].y >> frac_bits, 0, height - 1);
    const int x = c == 0 || c == 1 ? std::min(x0 + 1, width - 1) : x0;
    const int y = c == 0 || c == 2 ? std::min(y0 + 1, height - 1) : y0;
    return (std::uint64_t(y) * std::uint64_t(width) + std::uint64_t(x)) * std::uint64_t(pixel_bytes);
  };
  const std::uint64_t w = std::uint64_t(width);
  out.reserve(std::size_t(reads));
  if (reads < w) {
    for (std::uint64_t k = 0; k < reads; ++k) {
      const int p = int(k * w / reads);
      out.push_back({corner(p, 0), lt.go(p)});
    }
    return;
  }
  const std::uint64_t per = std::min<std::uint64_t>(reads / w, 4), lead = reads - per * w;
  const std::uint64_t go0 = lt.go(0);
  for (std::uint64_t k = 0; k < lead; ++k) out.push_back({corner(0, int(3 - k % 4)), std::min(k, go0)});
  for (int p = 0; p < width; ++p) {
    const std::uint64_t go = lt.go(p);
    for (std::uint64_t j = 0; j < per; ++j) {
      const std::uint64_t back = per - 1 - j;  // the pixel's last read at its own clock
      out.push_back({corner(p, int(j)), go >= back ? go - back : 0});
    }
  }
  // In the order the reader issues them (a pixel's reads can reach back before its neighbour's).
  std::stable_sort(out.begin(), out.end(),
                   [](const DramBanks::PixelRead& a, const DramBanks::PixelRead& b) { return a.clock < b.clock; });
}

}  // namespace lensvp::models
