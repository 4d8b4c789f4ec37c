// Real-time check of one delivered scanline, shared by the display models: pixel x is ready at
// first_ready + x·interval and shown at shown_0 + x·pixel_period; a pixel ready after its
// display time is late (an underrun).  Computed per line, not per pixel: the late pixels of a
// line are the x where the (linear) slack is negative.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <systemc>

namespace lensvp::models {

struct LatePixels {
  std::uint64_t count = 0;  // late pixels of the line
  int first = -1;           // first late x (-1: none)
  bool late(int x) const { return slack0 + step * x < -0.5; }
  double slack0 = 0, step = 0;  // ps: slack of pixel 0, slack change per pixel
};

inline LatePixels late_pixels(const sc_core::sc_time& first_ready, const sc_core::sc_time& interval,
                              const sc_core::sc_time& shown_0, const sc_core::sc_time& pixel_period, int width) {
  // In picoseconds as doubles (sc_time is unsigned: differences may be negative here); half a
  // ps of rounding is not late.
  const auto ps = [](const sc_core::sc_time& t) { return t.to_seconds() * 1e12; };
  LatePixels l;
  l.slack0 = ps(shown_0) - ps(first_ready);
  l.step = ps(pixel_period) - ps(interval);
  // The slack is linear in x: the late pixels are one run at the start (step > 0) or at the end
  // (step < 0) of the line.  Its edge from the division, then settled with late() itself.
  int lo = 0, hi = width;  // late pixels: [lo, hi)
  if (l.step > 0 || l.step < 0) {
    const double edge = (-0.5 - l.slack0) / l.step;  // slack0 + step·edge = -0.5
    int e = int(std::clamp(std::floor(edge), -1.0, double(width - 1)));
    if (l.step > 0) {  // late while x < edge
      while (e >= 0 && !l.late(e)) --e;
      while (e + 1 < width && l.late(e + 1)) ++e;
      hi = e + 1;
    } else {  // late once x > edge
      e = std::max(e, -1);
      while (e + 1 < width && !l.late(e + 1)) ++e;
      while (e >= 0 && l.late(e)) --e;
      lo = e + 1;
    }
  } else if (!l.late(0)) {
    hi = 0;
  }
  if (hi > lo) {
    l.first = lo;
    l.count = std::uint64_t(hi - lo);
  }
  return l;
}

}  // namespace lensvp::models
