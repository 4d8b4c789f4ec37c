// The firmware bus trace (--trace-bus): one line per device access, the same for the host-
// compiled firmware and the rv32 image, `<time> us R|W 0x<addr> 0x<value>[ ERROR]`.
#pragma once

#include <cstdint>
#include <iomanip>
#include <ostream>
#include <systemc>

namespace lensvp::platform {

inline void write_bus_trace(std::ostream& out, const sc_core::sc_time& at, bool write, std::uint32_t addr,
                            std::uint32_t value, bool ok) {
  out << std::fixed << std::setprecision(3) << at.to_seconds() * 1e6 << " us " << (write ? "W " : "R ") << "0x"
      << std::hex << std::setw(8) << std::setfill('0') << addr << " 0x" << std::setw(8) << value << std::dec
      << std::setfill(' ') << (ok ? "" : " ERROR") << "\n";
}

}  // namespace lensvp::platform
