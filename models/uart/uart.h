// The console UART on a CPU's bus: uart16550.h's registers behind a TLM-2.0 target socket.
// Byte accesses at offsets 0..7 (other sizes: TLM_BURST_ERROR_RESPONSE, other offsets:
// TLM_ADDRESS_ERROR_RESPONSE - an access fault for the core), one bus-clock cycle each;
// debug reads (a debugger's x/b) never consume a received byte.  The time a register
// access sees is simulated time plus the annotated delay.
#pragma once

#include <cstdint>
#include <string>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "common/clock.h"
#include "common/published.h"
#include "uart/uart16550.h"

namespace lensvp::models {

class Uart : public sc_core::sc_module, public Published {
 public:
  static constexpr std::uint32_t kSize = 0x100;  // the bus window (registers at 0..7)

  tlm_utils::simple_target_socket<Uart> bus;

  Uart(sc_core::sc_module_name name, Clock bus_clock, double uart_clock_hz = 1.8432e6);

  uart::Uart16550& regs() { return uart_; }
  // Counters for --stats: transmitted, dropped, received bytes, the input still unread, baud.
  void publish(nlohmann::json& out) const override;

 private:
  void b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  unsigned int transport_dbg(tlm::tlm_generic_payload& trans);

  Clock clk_;
  uart::Uart16550 uart_;
};

}  // namespace lensvp::models
