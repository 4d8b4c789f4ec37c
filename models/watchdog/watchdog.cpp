#include "watchdog/watchdog.h"

#include <nlohmann/json.hpp>

#include "common/word_register.h"

namespace lensvp::models {

Watchdog::Watchdog(sc_core::sc_module_name name, Clock timebase, Clock bus_clock)
    : sc_module(name), bus("bus"), timebase_(std::move(timebase)), clk_(std::move(bus_clock)) {
  bus.register_b_transport(this, &Watchdog::b_transport);
  bus.register_transport_dbg(this, &Watchdog::transport_dbg);
  SC_METHOD(check);
  sensitive << deadline_event_;
  dont_initialize();
}

std::uint32_t Watchdog::remaining(const sc_core::sc_time& at) const {
  if (!running_ || at >= deadline_) return 0;
  return static_cast<std::uint32_t>(timebase_.cycles_in(deadline_ - at));
}

std::uint32_t Watchdog::value(std::uint64_t off, const sc_core::sc_time& at) const {
  switch (off) {
    case kCtrl: return running_;
    case kTimeout: return timeout_;
    case kRemaining: return remaining(at);
    default: return 0;  // KICK reads 0
  }
}

void Watchdog::restart(const sc_core::sc_time& at, const sc_core::sc_time& delay) {
  deadline_ = at + timebase_.cycles(timeout_);
  deadline_event_.cancel();
  deadline_event_.notify(deadline_ - at + delay);
}

void Watchdog::b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  const std::uint64_t off = trans.get_address();
  if (!word_access(trans)) return;
  if (off > kRemaining) {
    trans.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return;
  }
  delay += clk_.cycles(1);
  const sc_core::sc_time at = sc_core::sc_time_stamp() + delay;
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
  if (trans.get_command() == tlm::TLM_READ_COMMAND) put_word(trans.get_data_ptr(), value(off, at));
  if (trans.get_command() != tlm::TLM_WRITE_COMMAND) return;
  const std::uint32_t v = get_word(trans.get_data_ptr());
  switch (off) {
    case kCtrl:
      if ((v & 1) && !running_) {
        running_ = true;
        restart(at, delay);
      }
      break;
    case kTimeout: timeout_ = v; break;
    case kKick:
      if (v != kKickKey) {
        trans.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
        break;
      }
      ++kicks_;
      if (running_) restart(at, delay);
      break;
    default: trans.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE); break;  // REMAINING is read-only
  }
}

unsigned int Watchdog::transport_dbg(tlm::tlm_generic_payload& trans) {
  if (trans.get_command() != tlm::TLM_READ_COMMAND || trans.get_address() % 4 || trans.get_data_length() % 4) return 0;
  unsigned char* p = trans.get_data_ptr();
  for (unsigned n = 0; n < trans.get_data_length(); n += 4) {
    const std::uint64_t off = trans.get_address() + n;
    if (off > kRemaining) return n;
    put_word(p + n, value(off, sc_core::sc_time_stamp()));
  }
  return trans.get_data_length();
}

void Watchdog::check() {
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  if (!running_ || expired_ || now < deadline_) return;  // (a kick moved the deadline)
  expired_ = now;
  on_expire(now);
  sc_core::sc_stop();
}

void Watchdog::publish(nlohmann::json& out) const {
  out["running"] = running_;
  out["timeout_ticks"] = timeout_;
  out["kicks"] = kicks_;
  out["expired_ms"] = expired_ ? nlohmann::json(expired_->to_seconds() * 1e3) : nlohmann::json(nullptr);
}

}  // namespace lensvp::models
