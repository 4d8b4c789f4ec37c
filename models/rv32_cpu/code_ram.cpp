#include "rv32_cpu/code_ram.h"

#include <algorithm>
#include <cstring>

namespace lensvp::models {

CodeRam::CodeRam(sc_core::sc_module_name name, std::uint32_t size_bytes, Clock clk)
    : sc_module(name), port("port"), clk_(std::move(clk)), mem_(size_bytes & ~3u, 0) {
  port.register_b_transport(this, &CodeRam::b_transport);
  port.register_transport_dbg(this, &CodeRam::transport_dbg);
  port.register_get_direct_mem_ptr(this, &CodeRam::get_direct_mem_ptr);
}

void CodeRam::b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  const std::uint64_t addr = trans.get_address();
  const unsigned int len = trans.get_data_length();
  if (trans.get_byte_enable_ptr() || trans.get_streaming_width() != len) {
    trans.set_response_status(tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
    return;
  }
  if ((len != 1 && len != 2 && len != 4) || addr % len != 0) {
    trans.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
    return;
  }
  if (addr >= mem_.size() || len > mem_.size() - addr) {
    trans.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return;
  }
  if (trans.get_command() == tlm::TLM_WRITE_COMMAND)
    std::memcpy(mem_.data() + addr, trans.get_data_ptr(), len);
  else if (trans.get_command() == tlm::TLM_READ_COMMAND)
    std::memcpy(trans.get_data_ptr(), mem_.data() + addr, len);
  delay += clk_.cycles(1);
  trans.set_dmi_allowed(true);
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
}

unsigned int CodeRam::transport_dbg(tlm::tlm_generic_payload& trans) {
  const std::uint64_t addr = trans.get_address();
  if (addr >= mem_.size()) return 0;
  const unsigned int len =
      static_cast<unsigned int>(std::min<std::uint64_t>(trans.get_data_length(), mem_.size() - addr));
  if (trans.get_command() == tlm::TLM_READ_COMMAND)
    std::memcpy(trans.get_data_ptr(), mem_.data() + addr, len);
  else if (trans.get_command() == tlm::TLM_WRITE_COMMAND)
    std::memcpy(mem_.data() + addr, trans.get_data_ptr(), len);
  else
    return 0;
  return len;
}

bool CodeRam::get_direct_mem_ptr(tlm::tlm_generic_payload& trans, tlm::tlm_dmi& dmi) {
  if (trans.get_address() >= mem_.size()) {
    dmi.set_start_address(mem_.size());
    dmi.set_end_address(~sc_dt::uint64(0));
    return false;
  }
  dmi.set_dmi_ptr(mem_.data());
  dmi.set_start_address(0);
  dmi.set_end_address(mem_.size() - 1);
  dmi.allow_read_write();
  dmi.set_read_latency(clk_.cycles(1));
  dmi.set_write_latency(clk_.cycles(1));
  return true;
}

}  // namespace lensvp::models
