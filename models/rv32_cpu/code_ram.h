// The soft core's code/data RAM: a single-port synchronous RAM on the control bus, loaded with
// the firmware image before reset.  The core fetches and reaches its data through DMI (the
// whole storage, read/write); b_transport (any 1/2/4-byte aligned access) and transport_dbg
// (byte-granular, untimed: the loader and the debugger) serve everyone else.
#pragma once

#include <cstdint>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "common/clock.h"

namespace lensvp::models {

class CodeRam : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<CodeRam> port;

  // size_bytes: a multiple of 4.  One clock cycle per access.
  CodeRam(sc_core::sc_module_name name, std::uint32_t size_bytes, Clock clk);

  std::uint32_t size_bytes() const { return static_cast<std::uint32_t>(mem_.size()); }
  std::uint8_t* data() { return mem_.data(); }
  const std::uint8_t* data() const { return mem_.data(); }

 private:
  void b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  unsigned int transport_dbg(tlm::tlm_generic_payload& trans);
  bool get_direct_mem_ptr(tlm::tlm_generic_payload& trans, tlm::tlm_dmi& dmi);

  Clock clk_;
  std::vector<std::uint8_t> mem_;
};

}  // namespace lensvp::models
