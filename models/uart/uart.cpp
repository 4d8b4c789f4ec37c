#include "uart/uart.h"

#include <nlohmann/json.hpp>

namespace lensvp::models {

namespace {
std::uint64_t ps(const sc_core::sc_time& t) { return static_cast<std::uint64_t>(t.to_seconds() * 1e12 + 0.5); }
}  // namespace

Uart::Uart(sc_core::sc_module_name name, Clock bus_clock, double uart_clock_hz)
    : sc_module(name), bus("bus"), clk_(std::move(bus_clock)), uart_(uart_clock_hz) {
  bus.register_b_transport(this, &Uart::b_transport);
  bus.register_transport_dbg(this, &Uart::transport_dbg);
}

void Uart::b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  if (trans.get_data_length() != 1 || trans.get_byte_enable_ptr() || trans.get_streaming_width() != 1) {
    trans.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
    return;
  }
  const std::uint64_t off = trans.get_address();
  if (off > uart::kScr) {
    trans.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return;
  }
  delay += clk_.cycles(1);
  const std::uint64_t now = ps(sc_core::sc_time_stamp() + delay);
  std::uint8_t* p = trans.get_data_ptr();
  if (trans.get_command() == tlm::TLM_WRITE_COMMAND)
    uart_.write(unsigned(off), now, *p);
  else if (trans.get_command() == tlm::TLM_READ_COMMAND)
    uart_.read(unsigned(off), now, *p);
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
}

unsigned int Uart::transport_dbg(tlm::tlm_generic_payload& trans) {
  if (trans.get_command() != tlm::TLM_READ_COMMAND) return 0;
  const std::uint64_t now = ps(sc_core::sc_time_stamp());
  unsigned int n = 0;
  for (; n < trans.get_data_length(); ++n)
    if (!uart_.peek(unsigned(trans.get_address() + n), now, trans.get_data_ptr()[n])) break;
  return n;
}

void Uart::publish(nlohmann::json& out) const {
  out["tx_bytes"] = uart_.transmitted();
  out["tx_dropped"] = uart_.dropped();
  out["rx_bytes"] = uart_.received();
  out["rx_unread"] = uart_.receive_pending();
  out["baud"] = uart_.baud();
}

}  // namespace lensvp::models
