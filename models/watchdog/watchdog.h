// A watchdog timer: firmware that stops kicking it is stuck, and the run ends there.
//
//   0x0 CTRL       [0] EN: starts the count; once started only reset stops it (writes of 0
//                  are ignored, as on most microcontrollers: a runaway program cannot disarm it)
//   0x4 TIMEOUT    ticks of the timebase (1 MHz on rc100: microseconds) a kick gives; resets to 0
//   0x8 KICK       write kKickKey: the count restarts at TIMEOUT; any other value is a bus error
//   0xC REMAINING  read-only: ticks left (0 when stopped)
//
// 32-bit aligned accesses only (others: TLM_BURST_ERROR_RESPONSE / TLM_ADDRESS_ERROR_RESPONSE).
// Enabling with TIMEOUT 0 expires at once.  Expiry is a timed event (no polling): it calls
// on_expire and stops the simulation.
#pragma once

#include <cstdint>
#include <optional>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "common/clock.h"
#include "common/probe.h"
#include "common/published.h"

namespace lensvp::models {

class Watchdog : public sc_core::sc_module, public Published {
 public:
  static constexpr std::uint32_t kCtrl = 0x0, kTimeout = 0x4, kKick = 0x8, kRemaining = 0xC, kSize = 0x1000;
  static constexpr std::uint32_t kKickKey = 0x4B49434B;  // "KICK"

  tlm_utils::simple_target_socket<Watchdog> bus;
  Probe<sc_core::sc_time> on_expire;  // when it expired (before the simulation stops)

  SC_HAS_PROCESS(Watchdog);
  Watchdog(sc_core::sc_module_name name, Clock timebase, Clock bus_clock);

  bool running() const { return running_; }
  std::uint64_t kicks() const { return kicks_; }
  const std::optional<sc_core::sc_time>& expired() const { return expired_; }
  std::uint32_t timeout_ticks() const { return timeout_; }
  // `running`, `timeout_ticks`, `kicks`, `expired_ms` (null when it did not).
  void publish(nlohmann::json& out) const override;

 private:
  void b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  unsigned int transport_dbg(tlm::tlm_generic_payload& trans);
  std::uint32_t remaining(const sc_core::sc_time& at) const;
  std::uint32_t value(std::uint64_t offset, const sc_core::sc_time& at) const;  // a register's read
  void restart(const sc_core::sc_time& at, const sc_core::sc_time& delay);
  void check();  // SC_METHOD on deadline_event_

  Clock timebase_, clk_;
  bool running_ = false;
  std::uint32_t timeout_ = 0;
  std::uint64_t kicks_ = 0;
  sc_core::sc_time deadline_;
  sc_core::sc_event deadline_event_;
  std::optional<sc_core::sc_time> expired_;
};

}  // namespace lensvp::models
