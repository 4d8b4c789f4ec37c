// Core-local interruptor (CLINT, SiFive layout): the machine timer and the software interrupt.
//
//   0x0000 msip      [0] drives MSIP
//   0x4000 mtimecmp  low word, 0x4004 high word: MTIP = (mtime >= mtimecmp); resets to all ones
//   0xBFF8 mtime     low word, 0xBFFC high word: ticks of the timebase since reset (writable)
//
// 32-bit aligned accesses only; other offsets and sizes answer TLM_ADDRESS_ERROR_RESPONSE or
// TLM_BURST_ERROR_RESPONSE.  mtime is simulated time at the timebase clock, never host time.
#pragma once

#include <cstdint>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "common/clock.h"

namespace lensvp::models {

class Clint : public sc_core::sc_module {
 public:
  static constexpr std::uint32_t kMsip = 0x0000, kMtimecmp = 0x4000, kMtime = 0xBFF8, kSize = 0x10000;

  tlm_utils::simple_target_socket<Clint> bus;
  sc_core::sc_out<bool> mtip;
  sc_core::sc_out<bool> msip;

  SC_HAS_PROCESS(Clint);
  // timebase: the clock mtime counts; bus: the clock of a register access (one cycle).
  Clint(sc_core::sc_module_name name, Clock timebase, Clock bus_clock);

  std::uint64_t mtime_at(const sc_core::sc_time& t) const;
  std::uint64_t mtimecmp() const { return mtimecmp_; }
  const Clock& timebase() const { return timebase_; }

 private:
  void b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  unsigned int transport_dbg(tlm::tlm_generic_payload& trans);
  bool read(std::uint64_t off, const sc_core::sc_time& at, std::uint32_t& v) const;
  bool write(std::uint64_t off, const sc_core::sc_time& at, std::uint32_t v);
  void update();  // the only writer of mtip/msip

  Clock timebase_, clk_;
  std::uint64_t mtimecmp_ = ~std::uint64_t(0);
  std::int64_t mtime_offset_ = 0;  // mtime writes
  bool msip_ = false;
  sc_core::sc_event changed_;
};

}  // namespace lensvp::models
