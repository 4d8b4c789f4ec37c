// An initiator socket that is never used: binds a target port that the board leaves
// unconnected (SystemC requires every socket bound), as an unused block-RAM port is tied
// off in the FPGA.
#pragma once

#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>

namespace lensvp::models {

struct TieOff : sc_core::sc_module {
  tlm_utils::simple_initiator_socket<TieOff> socket;
  explicit TieOff(sc_core::sc_module_name n) : sc_module(n), socket("socket") {}
};

}  // namespace lensvp::models
