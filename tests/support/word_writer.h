// A bus master for device tests: writes 32-bit words at the given times and keeps each
// answer (the test finisher, the watchdog).  One SC_THREAD; the script is set before
// sc_start.
#pragma once

#include <cstdint>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>

namespace lensvp::test {

struct WordWriter : sc_core::sc_module {
  struct Step {
    sc_core::sc_time at;  // when (waited for unless already past)
    std::uint32_t offset, value;
  };
  tlm_utils::simple_initiator_socket<WordWriter> bus{"bus"};
  std::vector<Step> script;
  std::vector<tlm::tlm_response_status> answers;
  SC_HAS_PROCESS(WordWriter);
  explicit WordWriter(sc_core::sc_module_name n) : sc_module(n) { SC_THREAD(run); }
  void run() {
    for (const Step& s : script) {
      if (s.at > sc_core::sc_time_stamp()) wait(s.at - sc_core::sc_time_stamp());
      std::uint32_t v = s.value;
      tlm::tlm_generic_payload gp;
      gp.set_command(tlm::TLM_WRITE_COMMAND);
      gp.set_address(s.offset);
      gp.set_data_ptr(reinterpret_cast<unsigned char*>(&v));
      gp.set_data_length(4);
      gp.set_streaming_width(4);
      gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
      sc_core::sc_time d = sc_core::SC_ZERO_TIME;
      bus->b_transport(gp, d);
      answers.push_back(gp.get_response_status());
    }
  }
};

}  // namespace lensvp::test
