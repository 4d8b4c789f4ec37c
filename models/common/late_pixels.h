// Real-time check of one delivered scanline, shared by the display models: pixel x is ready at
// first_ready + x·interval and shown at shown_0 + x·pixel_period; a pixel ready after its
// display time is late (an underrun).  Computed per line, not per pixel: the late pixels of a
// line are the x where the (linear) slack is negative.
#pragma once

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
  for (int x = 0; x < width; ++x)
    if (l.late(x)) {
      if (l.first < 0) l.first = x;
      ++l.count;
    }
  return l;
}

}  // namespace lensvp::models
