// The boards' temporal-decoupling quantum.  Every initiator synchronises before it reads
// state another process writes (bank roles, row tags, registers), and a quantum of up to one
// line period shows exactly what a 1 ns quantum shows (tests/platform/quantum_test.cpp).  A
// longer quantum lets a source book the single-port SRAM and tag rows up to that quantum ahead
// of the readers, so bursts may win the port in an order the hardware would not: a board
// simulated so is warned about.
#pragma once

#include <sstream>
#include <systemc>
#include <tlm>

namespace lensvp::models {

constexpr const char* kQuantumMsgId = "lensvp/quantum";

// At the start of simulation: SC_REPORT_WARNING when the global quantum exceeds `line`.
inline void warn_if_quantum_exceeds(const sc_core::sc_time& line, const char* board) {
  const sc_core::sc_time q = tlm::tlm_global_quantum::instance().get();
  if (q <= line) return;
  std::ostringstream m;
  m << board << ": the global quantum (" << q << ") is longer than a line (" << line
    << "): the frame source books the frame store's port and tags rows up to a quantum ahead of "
       "the display path, so what is shown may differ from the hardware; set "
       "tlm::tlm_global_quantum to at most the line period";
  SC_REPORT_WARNING(kQuantumMsgId, m.str().c_str());
}

}  // namespace lensvp::models
