// Boots the correction hardware over the bus the way firmware would: loads the LUT into its
// block RAM, writes k, the centre, the normalisation and the control register.  Every access
// is a TLM transaction through the router (the firmware CPU of a later board replaces this),
// issued at the master's local time, kept by a quantum keeper.
#pragma once

#include <cstdint>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/tlm_quantumkeeper.h>
#include <vector>

#include "core/correction.h"

namespace lensvp::platform {

class BootMaster : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<BootMaster> bus;

  struct Settings {
    core::PipelineParams params;
    core::InterpVariant interp;
    bool swap_vsync;
  };
  BootMaster(sc_core::sc_module_name name, Settings s);

  std::uint64_t accesses() const { return accesses_; }

 private:
  void boot();
  void write32(std::uint64_t addr, std::uint32_t value);

  Settings s_;
  std::uint64_t accesses_ = 0;
  tlm_utils::tlm_quantumkeeper qk_;  // its local time: synchronised once a quantum is used up
};

}  // namespace lensvp::platform
