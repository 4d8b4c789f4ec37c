#include "rc100/boot_master.h"

#include "lensvp_regs.h"

namespace lensvp::platform {

BootMaster::BootMaster(sc_core::sc_module_name name, Settings s) : sc_module(name), bus("bus"), s_(s) {
  SC_HAS_PROCESS(BootMaster);
  SC_THREAD(boot);
}

void BootMaster::write32(std::uint64_t addr, std::uint32_t value) {
  tlm::tlm_generic_payload gp;
  gp.set_command(tlm::TLM_WRITE_COMMAND);
  gp.set_address(addr);
  gp.set_data_ptr(reinterpret_cast<unsigned char*>(&value));
  gp.set_data_length(4);
  gp.set_streaming_width(4);
  gp.set_byte_enable_ptr(nullptr);
  gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  sc_core::sc_time delay = qk_.get_local_time();
  bus->b_transport(gp, delay);
  qk_.set(delay);
  ++accesses_;
  if (!gp.is_response_ok()) SC_REPORT_ERROR("lensvp/boot", ("write failed at " + std::to_string(addr)).c_str());
  if (qk_.need_sync()) qk_.sync();
}

void BootMaster::boot() {
  qk_.reset();
  const core::MagnificationLut lut;
  for (int i = 0; i < core::MagnificationLut::kEntries; ++i) write32(LENSVP_LUT_BASE + 4u * unsigned(i), lut.stored(i));
  const core::PipelineParams& p = s_.params;
  write32(LENSVP_REGS_BASE + LENSVP_REG_K, p.k_q16);
  write32(LENSVP_REGS_BASE + LENSVP_REG_CENTRE, std::uint32_t(p.cx2) | std::uint32_t(p.cy2) << 16);
  write32(LENSVP_REGS_BASE + LENSVP_REG_NORM, p.norm);
  write32(LENSVP_REGS_BASE + LENSVP_REG_NORM_SHIFT, std::uint32_t(p.norm_shift));
  write32(LENSVP_REGS_BASE + LENSVP_REG_LUT_CTRL, LENSVP_LUT_CTRL_VALID);
  write32(LENSVP_REGS_BASE + LENSVP_REG_IRQ_MASK, LENSVP_IRQ_ALL);
  const std::uint32_t interp = std::uint32_t(s_.interp == core::InterpVariant::four ? 0 : s_.interp == core::InterpVariant::cache1 ? 1 : 2);
  write32(LENSVP_REGS_BASE + LENSVP_REG_CTRL,
          LENSVP_CTRL_ENABLE | interp << LENSVP_CTRL_INTERP_SHIFT | (s_.swap_vsync ? LENSVP_CTRL_SWAP : 0));
  qk_.sync();  // the writes took this long
}

}  // namespace lensvp::platform
