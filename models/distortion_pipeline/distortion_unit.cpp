#include "distortion_pipeline/distortion_unit.h"

#include "common/frame_end.h"
#include "common/sideband.h"
#include "frame_store/bank_select.h"

#include <nlohmann/json.hpp>

#include <sstream>

#include "lensvp_regs.h"

namespace lensvp::models {

using sc_core::sc_time;

DistortionUnit::DistortionUnit(sc_core::sc_module_name name, Clock core_clock, BlockRam& lut, VgaTiming raster,
                               int frames)
    : sc_module(name), coords_out("coords_out"), lut_port("lut_port"), frame_end("frame_end"), regs_port("regs_port"),
      bank_port("bank_port"), clk_(core_clock), lut_(lut), raster_(std::move(raster)), frames_(frames),
      lut_latch_(core::MagnificationLut::kEntries, 0) {
  SC_HAS_PROCESS(DistortionUnit);
  SC_THREAD(scan);
}

void DistortionUnit::set_status_bits(std::uint32_t mask, bool on) {
  if (!sideband_write(regs_port, on ? ControlRegs::kStatusSet : ControlRegs::kStatusClear, mask))
    SC_REPORT_ERROR("lensvp/distortion", "the registers refused a STATUS write");
}

std::optional<core::PipelineParams> DistortionUnit::latch_config() {
  ControlRegs::Config c{};
  if (!sideband_read(regs_port, ControlRegs::kConfig, c)) SC_REPORT_ERROR("lensvp/distortion", "register latch failed");
  set_status_bits(LENSVP_STATUS_RUNNING, c.enable);
  latched_variant_ = -1;
  if (!c.enable) return std::nullopt;
  on_latch(c);
  // The datapath's muxes take the latched fields: the interpolator's variant (with each line)
  // and the frame store's swap policy.
  latched_variant_ = int(c.interp == LENSVP_INTERP_FOUR     ? core::InterpVariant::four
                         : c.interp == LENSVP_INTERP_CACHE2 ? core::InterpVariant::cache2
                                                            : core::InterpVariant::cache1);
  bank_select::swap_policy(bank_port, c.swap ? SwapPolicy::vsync : SwapPolicy::immediate);
  {
    // The table as the block RAM holds it (bus view: 4-byte words), read over the port.
    std::uint32_t words[core::MagnificationLut::kEntries];
    tlm::tlm_generic_payload gp;
    gp.set_command(tlm::TLM_READ_COMMAND);
    gp.set_address(0);
    gp.set_data_ptr(reinterpret_cast<unsigned char*>(words));
    gp.set_data_length(sizeof words);
    gp.set_streaming_width(sizeof words);
    if (lut_port->transport_dbg(gp) != sizeof words) SC_REPORT_ERROR("lensvp/distortion", "LUT block RAM read failed");
    for (int i = 0; i < core::MagnificationLut::kEntries; ++i)
      lut_latch_[std::size_t(i)] = static_cast<std::uint16_t>(words[i]);
  }
  core::PipelineParams p;
  p.width = width();
  p.height = height();
  p.cx2 = c.cx2;
  p.cy2 = c.cy2;
  p.k_q16 = c.k_q16;
  p.norm = c.norm;
  p.norm_shift = c.norm_shift;
  p.frac_bits = kCoordFracBits;
  const bool centre_ok = p.cx2 >= 0 && p.cx2 <= 2 * (p.width - 1) && p.cy2 >= 0 && p.cy2 <= 2 * (p.height - 1);
  if (!centre_ok || p.max_kr2_q16() >= core::kKR2One) {
    // Refused: the previous good configuration keeps running, the error is visible.
    set_status_bits(LENSVP_STATUS_ERR_KR2_RANGE, true);
    if (config_errors_++ == 0) {
      std::ostringstream m;
      m << "configuration refused (k = " << p.k_q16 / 65536.0 << ", centre " << p.cx2 / 2.0 << "," << p.cy2 / 2.0
        << "): k*r_u^2 reaches " << p.max_kr2_q16() / 65536.0 << ", the LUT covers [0, 1)";
      SC_REPORT_WARNING("lensvp/distortion", m.str().c_str());
    }
    return good_;
  }
  set_status_bits(LENSVP_STATUS_ERR_KR2_RANGE, false);
  good_ = p;
  return good_;
}

namespace {
bool same_params(const core::PipelineParams& a, const core::PipelineParams& b) {
  return a.width == b.width && a.height == b.height && a.cx2 == b.cx2 && a.cy2 == b.cy2 && a.k_q16 == b.k_q16 &&
         a.norm == b.norm && a.norm_shift == b.norm_shift && a.frac_bits == b.frac_bits;
}
}  // namespace

void DistortionUnit::key_mapping(const core::PipelineParams& p) {
  if (mapping_ && same_params(p, mapping_params_) && lut_latch_ == mapping_lut_) return;
  mapping_params_ = p;
  mapping_lut_ = lut_latch_;
  const std::size_t size = std::size_t(p.width) * std::size_t(p.height);
  if (!mapping_ || size != mapping_size_) {
    mapping_.reset(new core::Coord[size]);
    mapping_size_ = size;
  }
  mapping_made_.assign(std::size_t(p.height), false);
  ++mapping_id_;
}

void DistortionUnit::end_of_simulation() {
  mapping_.reset();  // (a new mapping id if the run goes on)
}

core::Coord* DistortionUnit::mapping_row(const core::DistortionPipeline& pipe, int y) {
  core::Coord* row = mapping_.get() + std::size_t(y) * std::size_t(width());
  if (!mapping_made_[std::size_t(y)]) {
    pipe.scanline(y, row);
    mapping_made_[std::size_t(y)] = true;
  }
  return row;
}

sc_time DistortionUnit::send(core::Coord* coords, ScanlineExt& ext, const sc_time& limit) {
  tlm::tlm_generic_payload gp;
  gp.set_command(tlm::TLM_WRITE_COMMAND);
  gp.set_address(std::uint64_t(ext.row < 0 ? 0 : ext.row));
  gp.set_data_ptr(reinterpret_cast<unsigned char*>(coords));
  gp.set_data_length(unsigned(std::size_t(width()) * sizeof(core::Coord)));
  gp.set_streaming_width(gp.get_data_length());
  gp.set_extension(&ext);
  sc_time now = sc_core::sc_time_stamp();
  sc_time delay = ext.start > now ? ext.start - now : sc_core::SC_ZERO_TIME;
  coords_out->b_transport(gp, delay);
  gp.clear_extension(&ext);
  if (!gp.is_response_ok()) SC_REPORT_ERROR("lensvp/distortion", "interpolator refused a scanline");
  now = sc_core::sc_time_stamp();  // (the delay counts from the return: the unit may have waited)
  const sc_time next = now + delay;
  qk_.set(std::min(std::max(ext.start, next), std::max(limit, now)) - now);
  if (qk_.need_sync()) qk_.sync();
  return next;
}

void DistortionUnit::sync_to(const sc_time& t) {
  const sc_time now = sc_core::sc_time_stamp();
  if (t <= now) return;
  qk_.set(t - now);
  qk_.sync();
}

void DistortionUnit::scan() {
  const VgaTiming& vga = raster_;
  const int w = width(), h = height();
  idle_line_.assign(std::size_t(w), core::Coord{0, 0});
  for (int f = 0; f < frames_; ++f) {
    qk_.set(vga.frame_start(f) > sc_core::sc_time_stamp() ? vga.frame_start(f) - sc_core::sc_time_stamp()
                                                            : sc_core::SC_ZERO_TIME);
    qk_.sync();  // vsync: what the registers hold now is what this frame runs with
    const FrameStore::Banks banks = bank_select::output_frame(bank_port);
    const int bank = banks.read_bank;
    if (!sideband_write(regs_port, ControlRegs::kBanks,
                        ControlRegs::Banks{banks.write_bank < 0 ? 1 - bank : banks.write_bank, bank}))
      SC_REPORT_ERROR("lensvp/distortion", "the registers refused the bank roles");
    const std::optional<core::PipelineParams> p = latch_config();
    std::optional<core::DistortionPipeline> pipe;
    if (p) {
      pipe.emplace(*p, lut_latch_.data());
      key_mapping(*p);
    }

    ScanlineExt ext;
    ext.frame = f;
    ext.coord_frame = p ? mapping_.get() : nullptr;
    ext.mapping = p ? mapping_id_ : 0;
    ext.bank = p ? bank : -1;  // -1: disabled, the interpolator sends black
    ext.variant = latched_variant_;
    sc_time next = vga.line_start(f, 0) - vga.line_period() * 2.0;  // decoupled: when the unit is free
    // Decoupled, this process never runs past the next vsync, whatever the unit's lag.
    const sc_time next_vsync = vga.frame_start(f + 1);
    if (pipe) {  // priming: the first row once more, in the vertical blanking
      ext.row = -1;
      ext.start = next;
      next = send(mapping_row(*pipe, 0), ext, next_vsync);
    }
    for (int y = 0; y < h; ++y) {
      // Decoupled, the next vsync resets the path: rows not started by then are never made
      // (the interpolator is told their coordinates, for the work the frame needed).
      if (decoupled_ && next >= next_vsync) {
        if (!pipe) break;
        ext.row = y;
        ext.start = next;
        ext.dropped = true;
        send(mapping_row(*pipe, y), ext, next_vsync);
        continue;
      }
      core::Coord* coords = idle_line_.data();  // disabled: no coordinates (the unit sends black)
      if (pipe) {
        coords = mapping_row(*pipe, y);
        lut_.account(0, std::uint64_t(w), 0);  // entry idx on port A
        lut_.account(1, std::uint64_t(w), 0);  // entry idx+1 (or idx-1) on port B
      }
      // The bank roles and the rows' input-frame tags are the decoder's.  The bank multiplexer
      // takes a line's bank when the previous line starts (its line-start loads are fetched
      // in that line's blanking): this process, and the interpolator it calls, reads them
      // synchronised to exactly then, never up to a quantum off.
      const sc_time latch = ext.start;  // still the previous line's start
      ext.row = y;
      ext.start = decoupled_ ? next : vga.line_start(f, y);  // lock-step: the line's horizontal blanking
      sync_to(latch);
      // With the immediate policy a swap takes effect from the next line (a tear).
      if (p) ext.bank = bank_select::line_bank(bank_port);
      next = send(coords, ext, next_vsync);
    }
    end_display_frame(frame_end, qk_, vga, f, "lensvp/distortion_pipeline");
    ++frames_run_;
    on_frame_done(f);
  }
  sc_core::sc_stop();
}

void DistortionUnit::publish(nlohmann::json& out) const {
  out["frames_run"] = frames_run_;
  out["config_errors"] = config_errors_;  // frames whose registers the pipeline refused (STATUS.ERR_*)
  out["mapping_id"] = mapping_id_;          // mappings made (a new one each time the registers or the LUT change)
}

}  // namespace lensvp::models
