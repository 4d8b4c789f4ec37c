// The interpolation unit's work over one output frame, in its own clocks, and a replay of it
// through an output FIFO at any core clock: what `required_clock_mhz` is found with when the
// unit is decoupled from the display.  Plain C++ (no SystemC).
//
// The unit runs free (one pixel a clock at most, the core's LineTiming at pacing 1):
//   priming    starts kPipelineClocks after prime_start (vertical blanking), prime_cycles long
//   line y     starts when the unit is free; pixel p leaves it (go_p + 1 + kInterpStages)
//              clocks after the line's start; the line holds the unit `cycles` clocks, plus
//              the FIFO's back-pressure
//   next vsync a line the unit has not started by then is never made (underruns)
// Frame-store port waits are not part of the demand (they depend on the decoder's timing).
#pragma once

#include <cstdint>
#include <vector>

#include "output_fifo/fifo_timing.h"

namespace lensvp::models {

struct LineDemand {
  std::uint32_t lead = 0, step = 1, cycles = 0;
  std::int64_t go = -1;  // offset of the line's per-pixel clocks in FrameDemand::go; -1: affine
};

struct FrameDemand {
  static constexpr int kPipelineClocks = 5;  // distortion pipeline, before the interpolator
  static constexpr int kInterpStages = 4;    // interpolation stages after it

  double prime_start_ps = 0;  // from the frame's vsync: the priming pass enters the pipeline
  std::uint64_t prime_cycles = 0;
  int width = 0;
  std::vector<LineDemand> lines;
  std::vector<std::uint32_t> go;

  void clear();
  std::uint64_t go_clock(const LineDemand& l, int p) const {
    return l.go >= 0 ? go[std::size_t(l.go) + std::size_t(p)] : l.lead + std::uint64_t(l.step) * std::uint64_t(p);
  }
  // Same work (what a replay depends on), for not replaying a frame twice.
  std::uint64_t fingerprint() const;
};

// Pixels of the frame not ready by their display time at `clock_mhz` through a FIFO of
// `depth` pixels onto `raster`; frame_ps: the display's frame period.
std::uint64_t late_pixels_through_fifo(const FrameDemand& d, double clock_mhz, int depth, const DisplayRaster& raster,
                                       double frame_ps);

}  // namespace lensvp::models
