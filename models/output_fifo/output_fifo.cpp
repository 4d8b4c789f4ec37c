#include "output_fifo/output_fifo.h"

#include <nlohmann/json.hpp>

#include <cmath>

#include "common/pixel_times.h"
#include "output_fifo/display_path.h"
#include "common/scanline_target.h"

namespace lensvp::models {

OutputFifo::OutputFifo(sc_core::sc_module_name name, int depth, int channels, Clock write_clock,
                       DisplayRaster raster, sc_core::sc_time frame_period, const BramDevice& device)
    : sc_module(name), in("in"), out("out"), channels_(channels), write_ps_(to_ps(write_clock.period())),
      frame_period_(frame_period), timing_(depth, write_ps_, raster),
      footprint_(dual_port_footprint(device, depth, 8 * channels)) {
  in.register_b_transport(this, &OutputFifo::b_transport);
  exit_.resize(std::size_t(raster.width));
  ready_.resize(std::size_t(raster.width));
}

void OutputFifo::b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay) {
  if (!accept_scanline_write(gp)) return;
  ScanlineExt* ext = nullptr;
  gp.get_extension(ext);
  const int w = timing_.raster().width;
  if (!ext || !gp.is_write() || gp.get_data_length() != std::size_t(w) * std::size_t(channels_) || ext->row < 0 ||
      ext->row >= timing_.raster().height) {
    gp.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    return;
  }
  if (ext->frame != frame_) {  // vsync: the FIFO starts the frame empty
    if (logging_fill_) timing_.drain_fill_log(), keep_fill_log();
    frame_ = ext->frame;
    timing_.begin_frame();
  }
  // Times from the frame's vsync, ps (precise within a frame, whatever the run's length).
  const sc_core::sc_time vsync = frame_period_ * double(ext->frame);
  const double first = to_ps(ext->first_ready - vsync);
  const double step = ext->pixel_interval_ps;
  pixel_times::line_times(first, step, ext->ready_ps, w, exit_.data());  // first + (ready_ps[x] or step·x)
  const double hold = timing_.push_line(ext->row, exit_.data(), w, ready_.data());
  if (hold > 0) backpressure_cycles_ += std::uint64_t(std::ceil(hold / write_ps_ - 1e-9));
  if (logging_fill_) keep_fill_log();

  // Downstream: the same pixels, with when the display can have each.
  const double ready0 = ready_[0];
  pixel_times::subtract(ready_.data(), ready0, w);
  ScanlineExt down = *ext;
  down.first_ready = vsync + from_ps(ready0);
  down.ready_ps = ready_.data();
  gp.clear_extension(ext);
  gp.set_extension(&down);
  out->b_transport(gp, delay);
  gp.clear_extension(&down);
  gp.set_extension(ext);
  ext->backpressure = from_ps(hold);
}

void OutputFifo::log_fill_changes() {
  logging_fill_ = true;
  timing_.log_fill(&frame_log_);
}

void OutputFifo::keep_fill_log() {
  const sc_core::sc_time vsync = frame_period_ * double(frame_ < 0 ? 0 : frame_);
  for (const FifoTiming::FillChange& c : frame_log_) fill_changes_.push_back({vsync + from_ps(c.at_ps), c.fill});
  frame_log_.clear();
}

std::vector<OutputFifo::FillChange> OutputFifo::take_fill_changes() {
  std::vector<FillChange> out;
  out.swap(fill_changes_);
  return out;
}

void OutputFifo::declare_params(params::ParamTree& t, const std::string& prefix, int default_depth) {
  t.integer(prefix + ".depth", 0, kMaxOutputFifo, default_depth, "pixels",
            "FIFO between the correction unit and the display, crossing from the core clock to the pixel clock "
            "(0: none, lock-step)");
}

void OutputFifo::publish(nlohmann::json& out) const {
  out["depth"] = depth();
  out["max_fill"] = max_fill();
  out["backpressure_cycles"] = backpressure_cycles();
  out["bram_blocks"] = bram_blocks();
}

}  // namespace lensvp::models
