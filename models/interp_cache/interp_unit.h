// The interpolation cache (Gribbon & Bailey 2004) as a SystemC module: it wraps the core's
// Interpolator (same bits, no second copy of the arithmetic) with ports and time.
//
// A scanline of coordinates arrives from the distortion pipeline; the unit reads the frame
// store's current read bank (data by DMI; its port cycles booked on the bank with a
// TLM_IGNORE_COMMAND burst, so conflicts with the decoder are arbitrated in time), keeps its
// row cache in block RAM (reads on port A, writes on port B, booked per line) and sends the
// pixel line to the DAC with the time its first pixel is ready and the pixel interval.
//
// Timing, in cycles of the core clock (the frame store's SRAM clock), from the core's
// schedule of the line (core::LineTiming):
//   line start  = max(start of the row's horizontal blanking + 5 pipeline stages, unit free)
//   lead        = clocks before pixel 0: the line-start loads (cache1: 4 reads), the
//                 look-ahead fetches (cache2: 16 clocks), or pixel 0's own reads (four: 3)
//   line clocks = lead + the pixels (1 clock each; 4 for four; + look-ahead stalls)
//                 + any wait for the bank port (all the line's reads booked as one burst)
//   pixel 0     ready after the lead and the 4 interpolation stages; the rest evenly after.
// The unit is re-synchronised at every frame (priming); lag never carries into the next frame.
#pragma once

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
#include "vga_dac/vga_timing.h"

namespace lensvp::models {

class InterpolationUnit : public sc_core::sc_module {
 public:
  static constexpr int kChannels = 3;
  static constexpr int kLatencyClocks = 4;  // the 2004 paper's four interpolation stages

  tlm_utils::simple_target_socket<InterpolationUnit> coords_in;
  tlm_utils::simple_initiator_socket<InterpolationUnit> frame_read;  // frame store read port
  tlm_utils::simple_initiator_socket<InterpolationUnit> pixels_out;  // to the DAC

  InterpolationUnit(sc_core::sc_module_name name, Clock core_clock, VgaTiming vga, FrameStore& store,
                    core::InterpVariant variant, const BramDevice& device);

  // Switching at run time keeps the block RAMs built for the variant at elaboration.
  void set_variant(core::InterpVariant v);
  core::InterpVariant variant() const { return variant_; }
  core::InterpCounters counters() const {
    core::InterpCounters n = retired_;
    return n += interp_->counters();
  }
  // Block RAMs of the row cache (one for cache1, two — even and odd rows — for cache2).
  const std::vector<std::unique_ptr<BlockRam>>& cache_rams() const { return rams_; }
  int bram_blocks() const;

  // Timing figures over the run.
  double required_clock_mhz() const { return required_mhz_; }
  std::uint64_t busy_cycles() const { return busy_cycles_; }
  std::uint64_t wait_cycles() const { return wait_cycles_; }
  // (the frame in progress included: the last frame is never closed by a priming pass)
  std::uint64_t max_frame_cycles() const { return std::max(max_frame_cycles_, frame_cycles_); }

 private:
  struct BankReader {
    const std::uint8_t* base;
    int row_bytes;
    const std::uint8_t* operator()(int x, int y) const { return base + y * row_bytes + x * kChannels; }
  };

  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  const std::uint8_t* bank_ptr(int bank);
  sc_core::sc_time book_reads(int bank, sc_core::sc_time start, std::uint64_t cycles);
  void make_rams(const BramDevice& device);

  Clock clk_;
  VgaTiming vga_;
  FrameStore& store_;
  core::InterpVariant variant_;
  std::unique_ptr<core::Interpolator<kChannels>> interp_;
  std::vector<std::unique_ptr<BlockRam>> rams_;
  BramDevice device_;
  const std::uint8_t* dmi_[2] = {nullptr, nullptr};
  std::vector<std::uint8_t> pixels_;
  core::InterpCounters retired_;  // counters of variants switched away from
  sc_core::sc_time free_at_;
  double required_mhz_ = 0;
  std::uint64_t busy_cycles_ = 0, wait_cycles_ = 0, frame_cycles_ = 0, max_frame_cycles_ = 0;
};

}  // namespace lensvp::models
