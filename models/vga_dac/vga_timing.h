// VGA 640x480@60 timing from the 25.175 MHz pixel clock: 800 x 525 total.
//   h: 640 active + 16 front porch + 96 sync + 48 back porch
//   v: 480 active + 10 front porch + 2 sync + 33 back porch
// In the model a frame period starts with its 45 blanking lines (vsync is the frame start),
// followed by the 480 active lines; a line period starts with its 160 blanking clocks,
// followed by the 640 active pixels.  So the display time of pixel (x, y) of frame f is
//   f·T_frame + (45 + y)·T_line + (160 + x)·T_pixel.
#pragma once

#include <systemc>

#include "common/clock.h"

namespace lensvp::models {

struct VgaTiming {
  Clock pixel_clock{"vga_pixel", 25.175};
  int h_active = 640, h_front = 16, h_sync = 96, h_back = 48;
  int v_active = 480, v_front = 10, v_sync = 2, v_back = 33;

  int h_total() const { return h_active + h_front + h_sync + h_back; }
  int v_total() const { return v_active + v_front + v_sync + v_back; }
  int h_blank() const { return h_total() - h_active; }
  int v_blank() const { return v_total() - v_active; }
  sc_core::sc_time line_period() const { return pixel_clock.cycles(std::uint64_t(h_total())); }
  sc_core::sc_time frame_period() const { return pixel_clock.cycles(std::uint64_t(h_total()) * v_total()); }
  double frame_rate() const { return pixel_clock.mhz * 1e6 / (double(h_total()) * v_total()); }

  sc_core::sc_time frame_start(int f) const { return frame_period() * double(f); }
  // Start of the line period (its horizontal blanking) of active row y.
  sc_core::sc_time line_start(int f, int y) const {
    return frame_start(f) + pixel_clock.cycles(std::uint64_t(v_blank() + y) * h_total());
  }
  // Display time of pixel x of active row y.
  sc_core::sc_time pixel_time(int f, int y, int x) const {
    return line_start(f, y) + pixel_clock.cycles(std::uint64_t(h_blank() + x));
  }
};

}  // namespace lensvp::models
