#include "interp_cache/interp_unit.h"

#include <algorithm>

#include "distortion_pipeline/distortion_unit.h"

namespace lensvp::models {

using sc_core::sc_time;

InterpolationUnit::InterpolationUnit(sc_core::sc_module_name name, Clock core_clock, VgaTiming vga,
                                     FrameStore& store, core::InterpVariant variant, const BramDevice& device)
    : sc_module(name), coords_in("coords_in"), frame_read("frame_read"), pixels_out("pixels_out"), clk_(core_clock),
      vga_(vga), store_(store), variant_(variant), device_(device),
      pixels_(std::size_t(store.width()) * kChannels) {
  coords_in.register_b_transport(this, &InterpolationUnit::b_transport);
  set_variant(variant);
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
  interp_ = std::make_unique<core::Interpolator<kChannels>>(v, store_.width(), store_.height(), kCoordFracBits);
  if (sc_core::sc_get_status() == sc_core::SC_ELABORATION) make_rams(device_);
}

int InterpolationUnit::bram_blocks() const {
  int n = 0;
  for (const auto& r : rams_) n += r->blocks();
  return n;
}

const std::uint8_t* InterpolationUnit::bank_ptr(int bank) {
  if (!dmi_[bank]) {
    tlm::tlm_generic_payload gp;
    tlm::tlm_dmi dmi;
    gp.set_command(tlm::TLM_READ_COMMAND);
    gp.set_address(std::uint64_t(bank) * FrameStore::kBankStride);
    if (!frame_read->get_direct_mem_ptr(gp, dmi) || !dmi.is_read_allowed())
      SC_REPORT_FATAL("lensvp/interp", "frame store refused DMI");
    dmi_[bank] = dmi.get_dmi_ptr();
  }
  return dmi_[bank];
}

sc_time InterpolationUnit::book_reads(int bank, sc_time start, std::uint64_t cycles) {
  // A timing-only burst: the data went by DMI, the port cycles are booked here.
  tlm::tlm_generic_payload gp;
  gp.set_command(tlm::TLM_IGNORE_COMMAND);
  gp.set_address(std::uint64_t(bank) * FrameStore::kBankStride);
  gp.set_data_length(unsigned(cycles * kChannels));
  gp.set_streaming_width(gp.get_data_length());
  gp.set_data_ptr(nullptr);
  sc_time delay = start - sc_core::sc_time_stamp();
  frame_read->b_transport(gp, delay);
  return sc_core::sc_time_stamp() + delay;
}

void InterpolationUnit::b_transport(tlm::tlm_generic_payload& gp, sc_time& delay) {
  ScanlineExt* ext = nullptr;
  gp.get_extension(ext);
  const int w = store_.width();
  if (!ext || gp.get_data_length() != std::size_t(w) * sizeof(core::Coord)) {
    gp.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    return;
  }
  const auto* coords = reinterpret_cast<const core::Coord*>(gp.get_data_ptr());
  const sc_time tclk = clk_.period();
  const sc_time earliest = ext->start + tclk * double(DistortionUnit::kLatencyClocks);

  if (ext->bank < 0) {  // correction disabled: black, on time
    std::fill(pixels_.begin(), pixels_.end(), 0);
    ext->first_ready = earliest;
    ext->pixel_interval = sc_core::SC_ZERO_TIME;
    ext->source_frame = -1;
  } else {
    BankReader reader{bank_ptr(ext->bank), w * kChannels};
    const core::InterpCounters before = interp_->counters();
    if (ext->row < 0) {  // priming: the unit restarts with the frame
      interp_->begin_frame();
      interp_->prime(coords, w, reader);
      free_at_ = earliest;
      max_frame_cycles_ = std::max(max_frame_cycles_, frame_cycles_);
      frame_cycles_ = 0;
    } else {
      interp_->scanline(coords, w, pixels_.data(), reader);
    }
    const core::InterpCounters& after = interp_->counters();
    // Port cycles: every frame-store read of the line (loads in blanking, fetches, priming).
    const std::uint64_t reads = (after.blanking_reads - before.blanking_reads) +
                                (after.priming_reads - before.priming_reads) +
                                (after.framestore_reads - before.framestore_reads);
    // Clocks: the core's schedule of the line (lead before pixel 0, then the pixels).
    const core::LineTiming lt = interp_->last_line();
    const sc_time start = std::max(earliest, free_at_);
    const sc_time booked = book_reads(ext->bank, start, reads);
    const std::uint64_t waited = clk_.cycles_in(booked - start) - std::min(clk_.cycles_in(booked - start), reads);
    const std::uint64_t cycles = lt.cycles + waited;
    free_at_ = start + tclk * double(cycles);
    busy_cycles_ += reads;
    wait_cycles_ += waited;
    frame_cycles_ += cycles;
    if (!rams_.empty()) {
      const std::uint64_t cr = after.cache_reads - before.cache_reads, cw = after.cache_writes - before.cache_writes;
      for (auto& ram : rams_) ram->account(0, cr, 0), ram->account(1, 0, cw);
    }
    if (ext->row >= 0) {
      ext->first_ready = start + tclk * double(lt.lead + 1 + kLatencyClocks);
      ext->pixel_interval = tclk * (double(cycles - lt.lead) / double(w));
      // The clock this line needs: every pixel by its display time, from the row's h-blank.
      const double avail_last = (vga_.pixel_time(ext->frame, ext->row, w - 1) - ext->start).to_seconds();
      // (its own work; waiting behind a lagging earlier line is not this line's demand)
      const double need = double(DistortionUnit::kLatencyClocks + kLatencyClocks + lt.cycles);
      required_mhz_ = std::max(required_mhz_, need / avail_last / 1e6);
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
    out.set_extension(ext);
    pixels_out->b_transport(out, delay);
    out.clear_extension(ext);
    if (!out.is_response_ok()) SC_REPORT_ERROR("lensvp/interp", "DAC refused a scanline");
  }
  gp.set_response_status(tlm::TLM_OK_RESPONSE);
}

}  // namespace lensvp::models
