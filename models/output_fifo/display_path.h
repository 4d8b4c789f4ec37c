// How a correction unit meets its display, and the clock it needs for it.  Plain C++.
//
// lock-step  (no output FIFO, the 2003 paper's design): the display's pixel clock is the core
//            clock / N, N an integer (N = 1 on the RC100: one clock for everything); the unit
//            starts each line's latency so that pixel 0 comes out in its display clock, and
//            pixel p must come out by its own display clock, N core clocks after pixel p-1.
//            Nothing holds a pixel that is early, nothing absorbs one that is late.
// fifo       an output FIFO of depth pixels between the unit and the display (output_fifo.h):
//            the unit runs as fast as it can, held up only when the FIFO is full; the core
//            clock is free (any frequency), the FIFO crosses the clock domains.
#pragma once

#include <functional>
#include <string>

namespace lensvp::models {

// Deepest output FIFO a run takes (pixels): a whole 720p frame and more.
constexpr int kMaxOutputFifo = 1 << 20;

struct DisplayPath {
  int fifo_depth = 0;        // pixels; 0: lock-step
  int clocks_per_pixel = 1;  // lock-step: core clock / pixel clock
  bool lockstep() const { return fifo_depth == 0; }
};

// N if core_mhz is N times pixel_mhz (to 1 part in 10^9), else 0.
int clock_multiple(double core_mhz, double pixel_mhz);

// The display path for a core clock: with fifo_depth 0 the clock must be a whole multiple of
// the pixel clock (std::invalid_argument saying so otherwise; `unit` names the producer).
DisplayPath display_path(double core_mhz, double pixel_mhz, int fifo_depth, const std::string& unit);

// The lowest clock in [lo, hi] MHz for which keeps_up(clock) holds, by bisection to
// rel_tol·clock (keeps_up must be monotonic: false below the answer, true above); returns the
// upper end of the final interval, or 0 if keeps_up(hi) is false.
double lowest_clock_mhz(const std::function<bool(double)>& keeps_up, double lo, double hi, double rel_tol);

// Relative tolerance of the clocks the models report as required (0.01 %).
constexpr double kRequiredClockTolerance = 1e-4;

}  // namespace lensvp::models
