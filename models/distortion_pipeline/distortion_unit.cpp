#include "distortion_pipeline/distortion_unit.h"

#include <sstream>

#include "lensvp_regs.h"

namespace lensvp::models {

using sc_core::sc_time;

DistortionUnit::DistortionUnit(sc_core::sc_module_name name, Clock core_clock, ControlRegs& regs, BlockRam& lut,
                               FrameStore& store, VgaDac& dac, int frames)
    : sc_module(name), coords_out("coords_out"), lut_port("lut_port"), clk_(core_clock), regs_(regs), lut_(lut), store_(store), dac_(dac),
      frames_(frames), lut_latch_(core::MagnificationLut::kEntries, 0) {
  SC_HAS_PROCESS(DistortionUnit);
  SC_THREAD(scan);
}

std::optional<core::PipelineParams> DistortionUnit::latch_config() {
  const ControlRegs::Config c = regs_.config();
  regs_.set_status_bits(LENSVP_STATUS_RUNNING, c.enable);
  if (!c.enable) return std::nullopt;
  if (on_latch) on_latch(c);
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
  p.width = store_.width();
  p.height = store_.height();
  p.cx2 = c.cx2;
  p.cy2 = c.cy2;
  p.k_q16 = c.k_q16;
  p.norm = c.norm;
  p.norm_shift = c.norm_shift;
  p.frac_bits = kCoordFracBits;
  const bool centre_ok = p.cx2 >= 0 && p.cx2 <= 2 * (p.width - 1) && p.cy2 >= 0 && p.cy2 <= 2 * (p.height - 1);
  if (!centre_ok || p.max_kr2_q16() >= core::kKR2One) {
    // Refused: the previous good configuration keeps running, the error is visible.
    regs_.set_status_bits(LENSVP_STATUS_ERR_KR2_RANGE, true);
    if (config_errors_++ == 0) {
      std::ostringstream m;
      m << "configuration refused (k = " << p.k_q16 / 65536.0 << ", centre " << p.cx2 / 2.0 << "," << p.cy2 / 2.0
        << "): k*r_u^2 reaches " << p.max_kr2_q16() / 65536.0 << ", the LUT covers [0, 1)";
      SC_REPORT_WARNING("lensvp/distortion", m.str().c_str());
    }
    return good_;
  }
  regs_.set_status_bits(LENSVP_STATUS_ERR_KR2_RANGE, false);
  good_ = p;
  return good_;
}

void DistortionUnit::send(std::vector<core::Coord>& coords, ScanlineExt& ext) {
  tlm::tlm_generic_payload gp;
  gp.set_command(tlm::TLM_WRITE_COMMAND);
  gp.set_address(std::uint64_t(ext.row < 0 ? 0 : ext.row));
  gp.set_data_ptr(reinterpret_cast<unsigned char*>(coords.data()));
  gp.set_data_length(unsigned(coords.size() * sizeof(core::Coord)));
  gp.set_streaming_width(gp.get_data_length());
  gp.set_extension(&ext);
  sc_time delay = ext.start - sc_core::sc_time_stamp();
  coords_out->b_transport(gp, delay);
  gp.clear_extension(&ext);
  if (!gp.is_response_ok()) SC_REPORT_ERROR("lensvp/distortion", "interpolator refused a scanline");
  qk_.set(ext.start - sc_core::sc_time_stamp());
  if (qk_.need_sync()) qk_.sync();
}

void DistortionUnit::scan() {
  const VgaTiming& vga = dac_.timing();
  const int w = store_.width(), h = store_.height();
  std::vector<core::Coord> coords(static_cast<std::size_t>(w));
  for (int f = 0; f < frames_; ++f) {
    qk_.set(vga.frame_start(f) - sc_core::sc_time_stamp());
    qk_.sync();  // vsync: what the registers hold now is what this frame runs with
    const int bank = store_.begin_output_frame(sc_core::sc_time_stamp());
    regs_.set_banks(store_.write_bank() < 0 ? 1 - bank : store_.write_bank(), bank);
    const std::optional<core::PipelineParams> p = latch_config();
    std::optional<core::DistortionPipeline> pipe;
    if (p) pipe.emplace(*p, lut_latch_.data());

    ScanlineExt ext;
    ext.frame = f;
    ext.bank = p ? bank : -1;  // -1: disabled, the interpolator sends black
    if (pipe) {  // priming: the first row once more, in the vertical blanking
      pipe->scanline(0, coords.data());
      ext.row = -1;
      ext.start = vga.line_start(f, 0) - vga.line_period() * 2.0;
      send(coords, ext);
    }
    for (int y = 0; y < h; ++y) {
      if (pipe) {
        pipe->scanline(y, coords.data());
        lut_.account(0, std::uint64_t(w), 0);  // entry idx on port A
        lut_.account(1, std::uint64_t(w), 0);  // entry idx+1 (or idx-1) on port B
      }
      ext.row = y;
      ext.start = vga.line_start(f, y);  // the line's horizontal blanking
      // With the immediate policy a swap takes effect from the next line (a tear).
      if (p) ext.bank = store_.bank_for_line(ext.start);
      send(coords, ext);
    }
    qk_.set(vga.pixel_time(f, h - 1, w - 1) + vga.pixel_clock.period() - sc_core::sc_time_stamp());
    qk_.sync();
    dac_.end_frame(f);
    ++frames_run_;
    if (on_frame_done) on_frame_done(f);
  }
  sc_core::sc_stop();
}

}  // namespace lensvp::models
