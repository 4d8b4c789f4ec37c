// The output FIFO (--output-fifo N) as a SystemC module: between the correction unit and the
// display, it decouples the FPGA core clock from the pixel clock.  Scanlines come in as TLM
// writes from the unit (ScanlineExt: when each pixel leaves the unit), go out to the display
// with when each can be read (FifoTiming: back-pressure, clock-domain crossing, underflow),
// and the back-pressure it put on the line goes back to the unit in the extension
// (ScanlineExt::backpressure), which starts its next line that much later.
// Storage: depth × 8·C bits of dual-port block RAM on the board's device (write port in the
// core-clock domain, read port in the pixel-clock domain).
#pragma once

#include "common/published.h"

#include "common/params.h"

#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>
#include <vector>

#include "block_ram/bram_geometry.h"
#include "common/clock.h"
#include "common/raster_timing.h"
#include "common/scanline.h"
#include "output_fifo/fifo_timing.h"

namespace lensvp::models {

// The raster a display timing reads, for the FIFO.
inline DisplayRaster display_raster(const RasterTiming& t) {
  DisplayRaster r;
  r.row0_ps = to_ps(t.pixel_time(0, 0, 0) - t.frame_start(0));
  r.line_ps = to_ps(t.line_period());
  r.pixel_ps = to_ps(t.pixel_clock.period());
  r.width = t.h_active;
  r.height = t.v_active;
  return r;
}

class OutputFifo : public sc_core::sc_module, public Published {
 public:
  // Counters and resources for --stats (`counters.<name>`).
  void publish(nlohmann::json& out) const override;
  // "<prefix>.depth": pixels of FIFO (0: none, the path runs in lock-step); the board gives
  // its default.
  static void declare_params(params::ParamTree& t, const std::string& prefix, int default_depth);
  tlm_utils::simple_target_socket<OutputFifo> in;     // from the unit (core clock)
  tlm_utils::simple_initiator_socket<OutputFifo> out;  // to the display (pixel clock)

  // frame_period: of the display (the FIFO's times are kept from each frame's vsync).
  OutputFifo(sc_core::sc_module_name name, int depth, int channels, Clock write_clock, DisplayRaster raster,
             sc_core::sc_time frame_period, const BramDevice& device);

  int depth() const { return timing_.depth(); }
  int max_fill() const { return timing_.max_fill(); }
  // Pixels held when the last line's last pixel went in (run traces).
  int line_fill() const { return timing_.fill_after_last_line(); }
  // Run traces (--series): the fewest and most pixels held while the last line went in, once
  // track_line_fill() is on (FifoTiming::track_line_fill).
  void track_line_fill() { timing_.track_line_fill(true); }
  std::pair<int, int> line_fill_range() const { return timing_.line_fill_range(); }
  // Run traces (--vcd): every change of the occupancy from now on (FifoTiming::log_fill), at
  // simulated time; take_fill_changes() hands over those logged so far and forgets them.
  struct FillChange {
    sc_core::sc_time at;
    int fill;
  };
  void log_fill_changes();
  std::vector<FillChange> take_fill_changes();
  // Producer time lost to a full FIFO over the run, in whole write-clock cycles: a line's hold,
  // continuous in the timing, stalls the producer's pipeline for the clock edges it covers
  // (rounded up per line).
  std::uint64_t backpressure_cycles() const { return backpressure_cycles_; }
  int bram_blocks() const { return footprint_.blocks; }
  const BramFootprint& footprint() const { return footprint_; }
  int width_bits() const { return 8 * channels_; }
  const FifoTiming& timing() const { return timing_; }

 private:
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);

  int channels_;
  double write_ps_;
  sc_core::sc_time frame_period_;
  FifoTiming timing_;
  BramFootprint footprint_;
  int frame_ = -1;
  std::uint64_t backpressure_cycles_ = 0;
  std::vector<double> exit_, ready_;
  bool logging_fill_ = false;
  std::vector<FifoTiming::FillChange> frame_log_;  // this frame's, from its vsync
  std::vector<FillChange> fill_changes_;
  void keep_fill_log();
};

}  // namespace lensvp::models
