// The interpolation cache (Gribbon & Bailey 2004) as a SystemC module: it wraps the core's
// Interpolator (same bits, no second copy of the arithmetic) with ports and time.
//
// A scanline of coordinates arrives from the distortion pipeline; the unit reads the frame
// store's current read bank (data by DMI; its port cycles booked on the bank with
// FrameStore::reserve, so conflicts with the decoder are arbitrated in time), keeps its row
// cache in block RAM (reads on port A, writes on port B, booked per line) and sends the
// pixel line on (to the DAC, or to an output FIFO) with when each pixel leaves the unit.
//
// Timing, in cycles of the core clock (the frame store's SRAM clock), from the core's
// schedule of the line (core::LineTiming: pixel p enters the interpolator at clock go_p of the
// line; lead = the line-start loads (cache1: 4), the look-ahead fetches (cache2: 16) or pixel
// 0's own reads (four: 3)); a pixel leaves the unit go_p + 1 + 4 clocks (its clock and the 4
// interpolation stages) after the line's start, which is 5 pipeline clocks after the
// pipeline's.  Any wait for the bank port (all the line's reads booked as one burst) delays the
// whole line.  Two display couplings (display_path.h):
//   lock-step  no buffer: the display clock is the core clock / N.  The pipeline starts each
//              line lead + 10 clocks before the line's first active pixel ("starting the
//              pipeline calculations during the horizontal blanking period", 2003), so pixel 0
//              comes out in its display clock; the core paces pixel p to clock lead + N·p, and
//              one that needs longer (four reads in one clock, a cache2 stall) is late.  Each
//              line starts at its own time: nothing carries over.
//   fifo       an output FIFO takes the pixels: the unit runs as fast as its reads allow (pacing
//              1), line after line, held up only by the FIFO's back-pressure
//              (ScanlineExt::backpressure); the pipeline presents the next line when the unit
//              is free.
// The unit is re-synchronised at every frame (priming); lag never carries into the next frame.
#pragma once

#include "common/published.h"

#include "common/params.h"

#include <algorithm>
#include <memory>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>
#include <vector>

#include "block_ram/block_ram.h"
#include "common/clock.h"
#include "common/scanline.h"
#include "core/interpolator.h"
#include "frame_store/frame_store.h"
#include "interp_cache/channel_interpolator.h"
#include "interp_cache/unit_schedule.h"
#include "output_fifo/display_path.h"
#include "vga_dac/vga_timing.h"

namespace lensvp::models {

class InterpolationUnit : public sc_core::sc_module, public Published {
 public:
  // Counters and resources for --stats (`counters.<name>`).
  void publish(nlohmann::json& out) const override;
  // "<prefix>.variant": four | cache1 | cache2 (the interpolator at boot); "<prefix>.frame_plan":
  // the frame plan's replay on or off (host speed only).
  static void declare_params(params::ParamTree& t, const std::string& prefix);
  static constexpr int kLatencyClocks = FrameDemand::kInterpStages;  // the 2004 paper's four stages

  tlm_utils::simple_target_socket<InterpolationUnit> coords_in;
  tlm_utils::simple_initiator_socket<InterpolationUnit> frame_read;  // frame store read port
  tlm_utils::simple_initiator_socket<InterpolationUnit> pixels_out;  // to the DAC or the output FIFO

  // vga: the display's timing (its pixel clock the core clock / N in lock-step).
  InterpolationUnit(sc_core::sc_module_name name, Clock core_clock, VgaTiming vga, FrameStore& store,
                    core::InterpVariant variant, const BramDevice& device, DisplayPath path = {});

  // Switching at run time keeps the block RAMs built for the variant at elaboration.  On the
  // board the latched CTRL.INTERP switches it, carried by each line (ScanlineExt::variant).
  void set_variant(core::InterpVariant v);
  core::InterpVariant variant() const { return variant_; }
  const DisplayPath& display_path() const { return path_; }
  int channels() const { return channels_; }  // samples a pixel (the frame store's)
  core::InterpCounters counters() const {
    core::InterpCounters n = retired_;
    return n += interp_->counters();
  }
  // Block RAMs of the row cache (one for cache1, two — even and odd rows — for cache2).
  const std::vector<std::unique_ptr<BlockRam>>& cache_rams() const { return rams_; }
  int bram_blocks() const;

  // The lowest core clock at which every pixel of every frame seen is ready by its display
  // time with this display path (lock-step: N_min times the pixel clock, N_min the fewest
  // clocks a pixel every line needs; fifo: found by replaying the frames' demand through the
  // FIFO, to kRequiredClockTolerance).  Frame-store port waits are not included.
  double required_clock_mhz() const;
  std::uint64_t busy_cycles() const { return busy_cycles_; }
  std::uint64_t wait_cycles() const { return wait_cycles_; }

 private:
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  void end_of_simulation() override { interp_->release_plan(); }  // (the plan is speed, not state)
  const std::uint8_t* bank_ptr(int bank);
  void invalidate_dmi(sc_dt::uint64 start, sc_dt::uint64 end);
  sc_core::sc_time book_reads(int bank, sc_core::sc_time start, std::uint64_t cycles, const core::Coord* coords,
                              const core::LineTiming& lt);
  void make_rams(const BramDevice& device);
  // The fewest clocks a pixel at which the last line is on time (lock-step).
  int line_clocks_per_pixel(int width);
  // Timing of a line whose pipeline starts at line_start: pixel p out at first_ready + ready_[p].
  void time_pixels(const core::LineTiming& lt, sc_core::sc_time start, ScanlineExt& ext);
  void record_line(const core::LineTiming& lt, int width);
  void close_frame() const;  // the frame's demand into the required clock (fifo)

  Clock clk_;
  VgaTiming vga_;
  FrameStore& store_;
  core::InterpVariant variant_;
  DisplayPath path_;
  int channels_;  // samples a pixel: the frame store's (3 BGR, 1 grey)
  std::unique_ptr<ChannelInterpolator> interp_;
  std::vector<std::unique_ptr<BlockRam>> rams_;
  BramDevice device_;
  const std::uint8_t* dmi_[2] = {nullptr, nullptr};
  std::vector<std::uint8_t> pixels_;
  std::vector<double> ready_;
  std::vector<DramBanks::PixelRead> line_reads_;  // a DRAM frame store: the line's reads
  bool frame_plan_;  // interp.frame_plan
  core::InterpCounters retired_;  // counters of variants switched away from
  sc_core::sc_time free_at_;
  int lockstep_clocks_needed_ = 1;
  // fifo: the demand of the frame in progress, and the frames already replayed
  mutable FrameDemand demand_;
  mutable std::vector<std::uint64_t> replayed_;
  mutable double fifo_required_mhz_ = 0;
  std::uint64_t busy_cycles_ = 0, wait_cycles_ = 0;
};

}  // namespace lensvp::models
