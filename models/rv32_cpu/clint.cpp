#include "rv32_cpu/clint.h"

namespace lensvp::models {

Clint::Clint(sc_core::sc_module_name name, Clock timebase, Clock bus_clock)
    : sc_module(name), bus("bus"), mtip("mtip"), msip("msip"), timebase_(std::move(timebase)), clk_(std::move(bus_clock)) {
  bus.register_b_transport(this, &Clint::b_transport);
  bus.register_transport_dbg(this, &Clint::transport_dbg);
  SC_METHOD(update);
  sensitive << changed_;
}

std::uint64_t Clint::mtime_at(const sc_core::sc_time& t) const {
  return timebase_.cycles_in(t) + static_cast<std::uint64_t>(mtime_offset_);
}

bool Clint::read(std::uint64_t off, const sc_core::sc_time& at, std::uint32_t& v) const {
  switch (off) {
    case kMsip: v = msip_; return true;
    case kMtimecmp: v = static_cast<std::uint32_t>(mtimecmp_); return true;
    case kMtimecmp + 4: v = static_cast<std::uint32_t>(mtimecmp_ >> 32); return true;
    case kMtime: v = static_cast<std::uint32_t>(mtime_at(at)); return true;
    case kMtime + 4: v = static_cast<std::uint32_t>(mtime_at(at) >> 32); return true;
    default: return false;
  }
}

bool Clint::write(std::uint64_t off, const sc_core::sc_time& at, std::uint32_t v) {
  const std::uint64_t now = mtime_at(at);
  switch (off) {
    case kMsip: msip_ = v & 1; break;
    case kMtimecmp: mtimecmp_ = (mtimecmp_ & ~0xFFFFFFFFull) | v; break;
    case kMtimecmp + 4: mtimecmp_ = (mtimecmp_ & 0xFFFFFFFFull) | (std::uint64_t(v) << 32); break;
    case kMtime: mtime_offset_ += static_cast<std::int64_t>(((now & ~0xFFFFFFFFull) | v) - now); break;
    case kMtime + 4: mtime_offset_ += static_cast<std::int64_t>(((now & 0xFFFFFFFFull) | (std::uint64_t(v) << 32)) - now); break;
    default: return false;
  }
  return true;
}

void Clint::b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  const std::uint64_t off = trans.get_address();
  if (trans.get_data_length() != 4 || off % 4 != 0 || trans.get_byte_enable_ptr() ||
      trans.get_streaming_width() != 4) {
    trans.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
    return;
  }
  delay += clk_.cycles(1);
  const sc_core::sc_time at = sc_core::sc_time_stamp() + delay;
  unsigned char* p = trans.get_data_ptr();
  std::uint32_t probe = 0;
  if (trans.get_command() == tlm::TLM_IGNORE_COMMAND) {  // no access: the address is checked only
    trans.set_response_status(read(off, at, probe) ? tlm::TLM_OK_RESPONSE : tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return;
  }
  bool ok;
  if (trans.get_command() == tlm::TLM_WRITE_COMMAND) {
    ok = write(off, at, std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
                            std::uint32_t(p[3]) << 24);
    if (ok) changed_.notify(delay);  // the lines follow when the write happens
  } else {
    std::uint32_t v = 0;
    ok = read(off, at, v);
    for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
  }
  trans.set_response_status(ok ? tlm::TLM_OK_RESPONSE : tlm::TLM_ADDRESS_ERROR_RESPONSE);
}

unsigned int Clint::transport_dbg(tlm::tlm_generic_payload& trans) {
  if (trans.get_command() != tlm::TLM_READ_COMMAND || trans.get_address() % 4 || trans.get_data_length() % 4) return 0;
  unsigned char* p = trans.get_data_ptr();
  for (unsigned int n = 0; n < trans.get_data_length(); n += 4) {
    std::uint32_t v = 0;
    if (!read(trans.get_address() + n, sc_core::sc_time_stamp(), v)) return n;
    for (int i = 0; i < 4; ++i) p[n + i] = static_cast<unsigned char>(v >> (8 * i));
  }
  return trans.get_data_length();
}

void Clint::update() {
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  const std::uint64_t t = mtime_at(now);
  mtip.write(t >= mtimecmp_);
  msip.write(msip_);
  if (t < mtimecmp_) {
    // Wake again when mtime reaches mtimecmp (not for a compare beyond any simulated run).
    const std::uint64_t ticks = mtimecmp_ - t;
    if (ticks < (std::uint64_t(1) << 40)) {
      const sc_core::sc_time at = timebase_.cycles(timebase_.cycles_in(now) + ticks);
      changed_.notify(at > now ? at - now : sc_core::SC_ZERO_TIME);
    }
  }
}

}  // namespace lensvp::models
