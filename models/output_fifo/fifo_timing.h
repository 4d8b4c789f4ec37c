// Timing of the output FIFO: a dual-clock (asynchronous) FIFO of `depth` pixels between a
// pixel producer (the interpolation or resampling unit, on the FPGA core clock) and a display
// that reads one pixel per pixel clock in the active area.  Plain C++ (no SystemC): the
// SystemC module (output_fifo.h) and the required-clock search (display_path.h) both run it.
//
// Per pixel p of a frame (p = y·width + x, in display order):
//   exit_p    when the producer would hand pixel p over if the FIFO never held it up
//   write_p   = exit_p + M, M = max over the line so far of (free_p - exit_p), 0 at the line's
//             start: back-pressure stalls the producer's whole pipeline, so a hold-up moves
//             every later pixel of the line (and the producer's next line, by M at its end)
//   free_p    when a slot is free for pixel p: pixel p-depth read (or dropped), seen in the
//             write domain through the full flag's synchroniser (kSyncClocks write clocks)
//   ready_p   = write_p + kSyncClocks read clocks: the write pointer's synchroniser (Gray code,
//             two flip-flops in the read domain) before the reader sees the pixel
//   read_p    = the pixel's display time d_p; a pixel not ready by then is an underrun: the
//             display shows magenta and the pixel is dropped when it arrives (the read pointer
//             keeps the scan), so its slot frees at max(d_p, ready_p).
// The FIFO is empty at every vsync (the frame's last pixel has been read or dropped).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace lensvp::models {

// When the display reads active pixel (y, x) of a frame: row0 + y·line + x·pixel, ps from the
// frame's vsync.
struct DisplayRaster {
  double row0_ps = 0, line_ps = 0, pixel_ps = 0;
  int width = 0, height = 0;
  double time_ps(std::int64_t p) const {
    return row0_ps + double(p / width) * line_ps + double(p % width) * pixel_ps;
  }
};

class FifoTiming {
 public:
  static constexpr int kSyncClocks = 2;  // two-flip-flop synchronisers, each way
  static constexpr int kBlock = 8;       // pixels push_line times one by one after one held up

  // depth >= 1 pixels; write_clock_ps: the producer's clock period.
  FifoTiming(int depth, double write_clock_ps, DisplayRaster raster);

  int depth() const { return depth_; }
  const DisplayRaster& raster() const { return raster_; }
  // Latency through the FIFO when it is empty: kSyncClocks read clocks, ps.
  double empty_latency_ps() const { return double(kSyncClocks) * raster_.pixel_ps; }

  // A new frame: the FIFO is empty.
  void begin_frame();
  // Row `row` of n pixels leaving the producer at exit_ps[x] (ps from the frame's vsync, in
  // order).  ready_ps[x] gets when each can be read.  Returns how long back-pressure held
  // the producer up over the line (M at its end), ps.
  double push_line(int row, const double* exit_ps, int n, double* ready_ps);

  // Most pixels held at once, over all frames.
  int max_fill() const { return max_fill_; }
  // Pixels held when the last pushed line's last pixel went in (run traces: a walk of up to
  // `depth` read times, on demand).
  int fill_after_last_line() const;
  // Producer time lost to a full FIFO, ps, over all frames.
  double backpressure_ps() const { return backpressure_ps_; }
  // Run traces: the occupancy at every write of a line, so that line_fill_range() has the fewest
  // pixels held just before one of the last line's pixels went in and the most just after (off:
  // the occupancy is followed only until the FIFO has been full once, and runs of pixels go at
  // once; the timing is the same either way).
  void track_line_fill(bool on) { track_line_fill_ = on; }
  std::pair<int, int> line_fill_range() const { return {line_fill_min_, line_fill_max_}; }
  // Run traces (--vcd): every change of the occupancy (a write in, a read or drop out), in time
  // order, appended to *log (nullptr: off; on, runs of pixels go one by one as for
  // track_line_fill).  A read is logged when a later write comes, or by drain_fill_log().
  struct FillChange {
    double at_ps;  // from the frame's vsync
    int fill;      // pixels held from then on
  };
  void log_fill(std::vector<FillChange>* log) { fill_log_ = log; }
  // The reads of every pixel still held (the frame is over: each is read or dropped by vsync).
  void drain_fill_log();

 private:
  int depth_;
  double write_sync_ps_;
  DisplayRaster raster_;
  std::vector<double> read_at_;  // ring (a power of two > depth): when pixel q is read or dropped
  std::int64_t first_ = -1;      // the frame's first pixel written (-1: none yet)
  std::int64_t read_ = 0;        // pixels read by the last write (occupancy tracking)
  std::int64_t last_p_ = -1;     // the last pixel written, and when
  double last_write_ = 0;
  int max_fill_ = 0;
  double backpressure_ps_ = 0;
  bool track_line_fill_ = false;
  std::vector<FillChange>* fill_log_ = nullptr;
  int line_fill_min_ = 0, line_fill_max_ = 0;
};

// A frame replayed through a FIFO at one clock, counting the pixels not ready in time: what
// the units' required-clock searches run (interp_cache/unit_schedule.h,
// resampling_unit/row_schedule.h).  Per row: fill exits(), then push_row().
class FifoReplay {
 public:
  FifoReplay(int depth, double write_clock_ps, DisplayRaster raster);
  double* exits() { return exit_.data(); }
  // Row `row` leaves the producer at exits(); returns the back-pressure hold, ps.
  double push_row(int row);
  // Rows from `row` on are never made (the next vsync came first).
  void drop_rows(int row) { late_ += std::uint64_t(fifo_.raster().height - row) * std::uint64_t(fifo_.raster().width); }
  std::uint64_t late() const { return late_; }

 private:
  FifoTiming fifo_;
  std::vector<double> exit_, ready_;
  std::uint64_t late_ = 0;
};

}  // namespace lensvp::models
