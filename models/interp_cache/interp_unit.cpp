#include "interp_cache/interp_unit.h"

#include <nlohmann/json.hpp>

#include "interp_cache/interp_counters_json.h"

#include <algorithm>
#include <limits>

#include "common/scanline_target.h"
#include "interp_cache/frame_reads.h"
#include "distortion_pipeline/distortion_unit.h"
#include "output_fifo/output_fifo.h"

namespace lensvp::models {

using sc_core::sc_time;

namespace {
constexpr int kOut = 1 + FrameDemand::kInterpStages;  // a pixel's own clock and the interpolation stages
}  // namespace

InterpolationUnit::InterpolationUnit(sc_core::sc_module_name name, Clock core_clock, VgaTiming vga,
                                     FrameStore& store, core::InterpVariant variant, const BramDevice& device,
                                     DisplayPath path)
    : sc_module(name), coords_in("coords_in"), frame_read("frame_read"), pixels_out("pixels_out"), clk_(core_clock),
      vga_(vga), store_(store), variant_(variant), path_(path), channels_(store.channels()), device_(device),
      pixels_(std::size_t(store.width()) * std::size_t(store.channels())), ready_(std::size_t(store.width())),
      frame_plan_(params::OwnParams(basename(), declare_params).flag("frame_plan")) {
  static_assert(DistortionUnit::kLatencyClocks == FrameDemand::kPipelineClocks, "one pipeline latency");
  coords_in.register_b_transport(this, &InterpolationUnit::b_transport);
  frame_read.register_invalidate_direct_mem_ptr(this, &InterpolationUnit::invalidate_dmi);
  demand_.width = store.width();
  set_variant(variant);
  // A bank about to be written may still hold values the plan reads later in this frame.
  // (By the bank's data, which is what its DMI grant points at, whether or not a grant is held.)
  store.before_write = [this](int bank) { interp_->source_will_change(store_.bank_data(bank)); };
}

void InterpolationUnit::make_rams(const BramDevice& device) {
  rams_.clear();
  const core::CacheGeometry g = interp_->cache_geometry();
  if (g.entries == 0) return;
  // cache2 is two memories (even / odd input rows), each half the entry.
  const int memories = variant_ == core::InterpVariant::cache2 ? 2 : 1;
  for (int m = 0; m < memories; ++m)
    rams_.push_back(std::make_unique<BlockRam>(sc_core::sc_gen_unique_name("row_cache"), device, g.entries,
                                               g.bits_per_entry / memories, clk_));
}

void InterpolationUnit::set_variant(core::InterpVariant v) {
  if (interp_ && v == variant_) return;
  if (interp_) retired_ += interp_->counters();
  variant_ = v;
  interp_ = make_channel_interpolator(channels_, v, store_.width(), store_.height(), kCoordFracBits);
  interp_->set_pacing(path_.lockstep() ? path_.clocks_per_pixel : 1);
  interp_->set_plan(frame_plan_);
  if (sc_core::sc_get_status() == sc_core::SC_ELABORATION) make_rams(device_);
}

int InterpolationUnit::bram_blocks() const {
  int n = 0;
  for (const auto& r : rams_) n += r->blocks();
  return n;
}

// The bank's frame by DMI: the grant must cover the whole frame (width x height pixels from
// the bank's base, as the store places it), and is dropped when the store invalidates it.
const std::uint8_t* InterpolationUnit::bank_ptr(int bank) {
  if (!dmi_[bank]) {
    tlm::tlm_generic_payload gp;
    tlm::tlm_dmi dmi;
    const std::uint64_t base = store_.bank_base(bank);
    const std::uint64_t last = base + std::uint64_t(store_.width()) * store_.height() * channels_ - 1;
    gp.set_command(tlm::TLM_READ_COMMAND);
    gp.set_address(base);
    if (!frame_read->get_direct_mem_ptr(gp, dmi) || !dmi.is_read_allowed() || dmi.get_start_address() > base ||
        dmi.get_end_address() < last)
      SC_REPORT_FATAL("lensvp/interp", "frame store refused DMI onto a whole bank");
    dmi_[bank] = dmi.get_dmi_ptr() + (base - dmi.get_start_address());
  }
  return dmi_[bank];
}

void InterpolationUnit::invalidate_dmi(sc_dt::uint64 start, sc_dt::uint64 end) {
  const std::uint64_t bytes = std::uint64_t(store_.width()) * store_.height() * channels_;
  for (int bank = 0; bank < 2; ++bank) {
    const std::uint64_t base = store_.bank_base(bank);
    if (start <= base + bytes - 1 && base <= end) dmi_[bank] = nullptr;
  }
}

sc_time InterpolationUnit::book_reads(int bank, sc_time start, std::uint64_t cycles, const core::Coord* coords,
                                      const core::LineTiming& lt) {
  // The data went by DMI; the port cycles are booked on the bank (arbitrated with the decoder),
  // or, in a DRAM, the reads at their addresses (frame_reads.h).
  if (store_.dram()) {
    place_line_reads(coords, store_.width(), store_.height(), kCoordFracBits, channels_, cycles, lt, line_reads_);
    return store_.read_pixels(bank, start, line_reads_);
  }
  sc_time waited;
  store_.reserve(bank, FrameStore::kDisplay, start, cycles, &waited);
  return waited;
}

int InterpolationUnit::line_clocks_per_pixel(int width) {
  switch (variant_) {
    case core::InterpVariant::cache1: return 1;  // one read a pixel
    case core::InterpVariant::four: return 4;    // four reads a pixel on one port
    default: break;
  }
  // cache2: the fewest clocks a pixel at which the look-ahead never stalls this line.
  for (int n = 1; n < path_.clocks_per_pixel; ++n)
    if (interp_->timing_at(n, width).stalls == 0) return n;
  if (interp_->last_line().stalls == 0) return path_.clocks_per_pixel;
  for (int n = path_.clocks_per_pixel + 1;; ++n)
    if (interp_->timing_at(n, width).stalls == 0) return n;  // 4 fetches a pixel at most: ends by 4
}

void InterpolationUnit::time_pixels(const core::LineTiming& lt, sc_time start, ScanlineExt& ext) {
  const double tps = clk_.period_ps();
  const std::uint64_t go0 = lt.go(0);
  ext.first_ready = start + clk_.cycles(go0 + kOut);
  if (lt.go_clocks) {
    for (std::size_t p = 0; p < ready_.size(); ++p) ready_[p] = double(lt.go_clocks[p] - go0) * tps;
    ext.ready_ps = ready_.data();
  } else {
    ext.pixel_interval_ps = double(lt.step) * tps;
    ext.ready_ps = nullptr;
  }
}

void InterpolationUnit::record_line(const core::LineTiming& lt, int width) {
  LineDemand l;
  l.lead = std::uint32_t(lt.lead);
  l.step = std::uint32_t(lt.step);
  l.cycles = std::uint32_t(lt.cycles);
  if (lt.go_clocks) {
    l.go = std::int64_t(demand_.go.size());
    demand_.go.insert(demand_.go.end(), lt.go_clocks, lt.go_clocks + width);
  }
  demand_.lines.push_back(l);
}

void InterpolationUnit::close_frame() const {
  if (path_.lockstep() || demand_.lines.empty()) return;
  const std::uint64_t fp = demand_.fingerprint();
  if (std::find(replayed_.begin(), replayed_.end(), fp) != replayed_.end()) return;
  replayed_.push_back(fp);
  const DisplayRaster raster = display_raster(vga_);
  const double frame_ps = to_ps(vga_.frame_period());
  const double mhz = lowest_clock_mhz(
      [&](double f) { return late_pixels_through_fifo(demand_, f, path_.fifo_depth, raster, frame_ps) == 0; }, 1.0,
      4000.0, kRequiredClockTolerance);
  fifo_required_mhz_ = std::max(fifo_required_mhz_, mhz > 0 ? mhz : std::numeric_limits<double>::infinity());
}

double InterpolationUnit::required_clock_mhz() const {
  if (path_.lockstep()) return lockstep_clocks_needed_ * vga_.pixel_clock.mhz;
  close_frame();
  return fifo_required_mhz_;
}

void InterpolationUnit::b_transport(tlm::tlm_generic_payload& gp, sc_time& delay) {
  if (!accept_scanline_write(gp)) return;
  ScanlineExt* ext = nullptr;
  gp.get_extension(ext);
  const int w = store_.width();
  if (!ext || gp.get_data_length() != std::size_t(w) * sizeof(core::Coord)) {
    gp.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    return;
  }
  // The frame's latched CTRL.INTERP travels with its lines: the variant switches at a frame's first.
  if (ext->variant >= 0) set_variant(core::InterpVariant(ext->variant));
  const auto* coords = reinterpret_cast<const core::Coord*>(gp.get_data_ptr());
  if (ext->dropped) {  // past the next vsync: never made, only its demand counted
    if (ext->bank >= 0 && !path_.lockstep()) {
      record_line(interp_->timing_of(coords, w, bank_ptr(ext->bank), w * channels_), w);
    }
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
    return;
  }
  const sc_time tclk = clk_.period();
  const sc_time earliest = ext->start + tclk * double(DistortionUnit::kLatencyClocks);
  sc_time start = std::max(earliest, free_at_);  // the interpolator's first clock on the line
  std::uint64_t cycles = 0;                      // clocks the line holds the unit

  if (ext->bank < 0) {  // correction disabled: black, one pixel a clock (lock-step: on time)
    std::fill(pixels_.begin(), pixels_.end(), 0);
    ext->source_frame = -1;
    ext->ready_ps = nullptr;
    if (path_.lockstep()) {
      ext->first_ready = vga_.pixel_time(ext->frame, std::max(ext->row, 0), 0);
      ext->pixel_interval_ps = vga_.pixel_clock.period_ps();
    } else {
      ext->first_ready = start + clk_.cycles(kOut);
      ext->pixel_interval_ps = clk_.period_ps();
      cycles = std::uint64_t(w);
    }
  } else {
    const std::uint8_t* bank = bank_ptr(ext->bank);
    const core::InterpCounters before = interp_->counters();
    if (ext->row < 0) {  // priming: the unit restarts with the frame
      close_frame();
      demand_.clear();
      demand_.prime_start_ps = to_ps(ext->start - vga_.frame_start(ext->frame));
      interp_->begin_frame();
      interp_->set_coordinate_frame(static_cast<const core::Coord*>(ext->coord_frame), ext->mapping);
      interp_->prime(coords, w, bank, w * channels_);
      start = free_at_ = earliest;
    } else {
      interp_->scanline(coords, w, pixels_.data(), bank, w * channels_);
    }
    const core::InterpCounters& after = interp_->counters();
    // Port cycles: every frame-store read of the line (loads in blanking, fetches, priming).
    std::uint64_t reads = (after.blanking_reads - before.blanking_reads) +
                          (after.priming_reads - before.priming_reads) +
                          (after.framestore_reads - before.framestore_reads);
    const core::LineTiming lt = interp_->last_line();
    if (ext->row >= 0 && path_.lockstep()) {
      // Scan-driven: pixel 0 out in its display clock; the port is the line's for one line
      // period at most (the next line starts on time whatever this one did).
      start = vga_.pixel_time(ext->frame, ext->row, 0) - clk_.cycles(lt.lead + kOut);
      reads = std::min(reads, clk_.cycles_in(vga_.line_period()));
    }
    const sc_time before_booking = sc_core::sc_time_stamp();
    const sc_time late = book_reads(ext->bank, start, reads, coords, lt);
    const sc_time waited_here = sc_core::sc_time_stamp() - before_booking;  // (a DRAM store waits for the line)
    delay = delay > waited_here ? delay - waited_here : sc_core::SC_ZERO_TIME;
    std::uint64_t waited = clk_.cycles_in(late);
    if (store_.dram() && late > clk_.cycles(waited)) ++waited;  // (a DRAM's lateness: whole core clocks, up)
    cycles = lt.cycles + waited;
    start += clk_.cycles(waited);
    busy_cycles_ += reads;
    wait_cycles_ += waited;
    if (!rams_.empty()) {
      const std::uint64_t cr = after.cache_reads - before.cache_reads, cw = after.cache_writes - before.cache_writes;
      for (auto& ram : rams_) ram->account(0, cr, 0), ram->account(1, 0, cw);
    }
    if (ext->row < 0) {
      demand_.prime_cycles = lt.cycles;
      free_at_ = start + clk_.cycles(cycles);
    } else {
      time_pixels(lt, start, *ext);
      if (path_.lockstep()) lockstep_clocks_needed_ = std::max(lockstep_clocks_needed_, line_clocks_per_pixel(w));
      else record_line(lt, w);
      // Which input frame the pixels came from: the rows the line touched.
      int ymin = store_.height(), ymax = 0;
      for (int x = 0; x < w; x += 8) {
        ymin = std::min(ymin, coords[x].y >> kCoordFracBits);
        ymax = std::max(ymax, (coords[x].y >> kCoordFracBits) + 1);
      }
      ymax = std::min(ymax, store_.height() - 1);
      const int src = store_.row_frame(ext->bank, ymin);
      ext->source_frame = src;
      ext->mixed_source = false;
      for (int r = ymin + 1; r <= ymax; ++r)
        if (store_.row_frame(ext->bank, r) != src) ext->mixed_source = true;
    }
  }
  if (ext->row >= 0) {
    tlm::tlm_generic_payload out;
    out.set_command(tlm::TLM_WRITE_COMMAND);
    out.set_address(std::uint64_t(ext->row));
    out.set_data_ptr(pixels_.data());
    out.set_data_length(unsigned(pixels_.size()));
    out.set_streaming_width(unsigned(pixels_.size()));
    out.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    ext->backpressure = sc_core::SC_ZERO_TIME;
    out.set_extension(ext);
    pixels_out->b_transport(out, delay);
    out.clear_extension(ext);
    if (!out.is_response_ok()) SC_REPORT_ERROR("lensvp/interp", "display path refused a scanline");
    if (!path_.lockstep()) free_at_ = start + clk_.cycles(cycles) + ext->backpressure;
  }
  // Decoupled, the pipeline presents the next line once the unit is free for it.
  if (!path_.lockstep()) {
    const sc_time next = free_at_ - std::min(free_at_, tclk * double(DistortionUnit::kLatencyClocks));
    delay = next > sc_core::sc_time_stamp() ? next - sc_core::sc_time_stamp() : sc_core::SC_ZERO_TIME;
  }
  gp.set_response_status(tlm::TLM_OK_RESPONSE);
}

void InterpolationUnit::declare_params(params::ParamTree& t, const std::string& prefix) {
  t.choice(prefix + ".variant", {"four", "cache1", "cache2"}, "cache1",
           "interpolator: four frame-store reads a pixel, or the 2004 row cache (cache1: one read a pixel; cache2: "
           "two rows cached)");
  t.flag(prefix + ".frame_plan", true,
         "replay a frame's plan when the mapping repeats (the host's speed only: the same bits either way)");
}

void InterpolationUnit::publish(nlohmann::json& out) const {
  out["busy_cycles"] = busy_cycles_;
  out["wait_cycles"] = wait_cycles_;
  out["bram_blocks"] = bram_blocks();
  out["required_clock_mhz"] = required_clock_mhz();
  out["counters"] = interp_counters_json(counters());
}

}  // namespace lensvp::models
