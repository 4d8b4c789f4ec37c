// The resampling unit's work over one output frame, replayed through an output FIFO at any
// clock: what the unit's `required_clock_mhz` is found with when it is decoupled from the
// 720p output.  Plain C++ (no SystemC).  It follows ResamplingUnit::scan (resampling_unit.h):
//   fills       input row r into the line buffer: width + 1 clocks (an SRAM burst, then the
//               line-buffer write one clock behind), back to back, except that a fill which
//               would overwrite a row the unit still reads waits until the unit is free
//   row y       starts at max(unit free, its last input row filled); pixel x leaves the unit
//               latency + x·II clocks later; the row holds the unit width·II clocks plus the
//               FIFO's back-pressure
//   next vsync  a row the unit has not started by then is never made (underruns)
// Frame-store port waits (the camera writing the same bank) are not part of it.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "output_fifo/fifo_timing.h"

namespace lensvp::models {

struct RowWork {
  int width = 0;
  int ii = 2;             // clocks per output pixel
  int latency = 0;        // clocks from a row's start to its first pixel
  int buffer_lines = 0;   // line-buffer capacity, rows
  std::vector<std::pair<int, int>> input_rows;  // per output row: first, last input row read
};

// Pixels of a frame not ready by their display time at `clock_mhz` through a FIFO of `depth`
// pixels onto `raster` (frame_ps: the output's frame period).
std::uint64_t late_pixels_through_fifo(const RowWork& w, double clock_mhz, int depth, const DisplayRaster& raster,
                                       double frame_ps);

}  // namespace lensvp::models
