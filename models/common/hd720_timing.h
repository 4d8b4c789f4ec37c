// 720p raster timing (SMPTE 296M) from the 74.25 MHz sample clock, shared by the 720p source
// and sink.  1280 x 720 active; 750 lines a frame; 1650 clocks a line at 60 Hz, 1980 at 50 Hz
// (only the horizontal front porch differs).
//   h: 1280 active + front porch (110 at 60 Hz, 440 at 50 Hz) + 40 sync + 220 back porch
//   v:  720 active +   5 front porch + 5 sync + 20 back porch
// In the model a frame period starts at vsync: 5 sync + 20 back-porch lines, the 720 active
// lines, then the 5 front-porch lines.  A line period starts with its blanking (front porch,
// sync, back porch: h_blank clocks), followed by the 1280 active samples.  So sample (x, y)
// of frame f is at
//   f·T_frame + (25 + y)·T_line + (h_blank + x)·T_sample.
#pragma once

#include <stdexcept>
#include <string>
#include <systemc>

#include "common/clock.h"

namespace lensvp::models {

struct Hd720Timing {
  Clock pixel_clock{"hd720_sample", 74.25};
  int h_active = 1280, h_front = 110, h_sync = 40, h_back = 220;
  int v_active = 720, v_front = 5, v_sync = 5, v_back = 20;

  int h_total() const { return h_active + h_front + h_sync + h_back; }
  int v_total() const { return v_active + v_front + v_sync + v_back; }
  int h_blank() const { return h_total() - h_active; }
  int v_blank() const { return v_total() - v_active; }
  double frame_rate() const { return pixel_clock.mhz * 1e6 / (double(h_total()) * v_total()); }
  // Active samples a second.
  double active_pixel_rate() const { return double(h_active) * v_active * frame_rate(); }
  sc_core::sc_time line_period() const { return pixel_clock.cycles(std::uint64_t(h_total())); }
  sc_core::sc_time frame_period() const { return pixel_clock.cycles(std::uint64_t(h_total()) * v_total()); }

  sc_core::sc_time frame_start(int f) const { return frame_period() * double(f); }
  // Start of the line period (its horizontal blanking) of active row y.
  sc_core::sc_time line_start(int f, int y) const {
    return frame_start(f) + pixel_clock.cycles(std::uint64_t(v_sync + v_back + y) * h_total());
  }
  // Time of active sample x of row y.
  sc_core::sc_time pixel_time(int f, int y, int x) const {
    return line_start(f, y) + pixel_clock.cycles(std::uint64_t(h_blank() + x));
  }
};

// 720p60 (1650 x 750) or 720p50 (1980 x 750); other rates are refused.
inline Hd720Timing hd720_timing(int fps) {
  Hd720Timing t;
  if (fps == 60) t.h_front = 110;
  else if (fps == 50) t.h_front = 440;
  else throw std::invalid_argument("720p frame rate " + std::to_string(fps) + " is not one of: 50, 60");
  return t;
}

}  // namespace lensvp::models
