// A named clock as a period: timing is written in clock cycles and converted to sc_time here,
// in one place (no process is woken per cycle).
#pragma once

#include <cstdint>
#include <string>
#include <systemc>

namespace lensvp::models {

struct Clock {
  std::string name;
  double mhz = 0;

  sc_core::sc_time period() const { return sc_core::sc_time(1e3 / mhz, sc_core::SC_NS); }
  sc_core::sc_time cycles(std::uint64_t n) const { return sc_core::sc_time(double(n) * 1e3 / mhz, sc_core::SC_NS); }
  // Whole cycles elapsed in t (floor).  Every time made by cycles() is rounded to the time
  // resolution, so a difference of two such times (a wait, a burst) can fall short of its
  // whole cycles by up to two resolution steps (1 ps each at the default): that shortfall is
  // rounding, not a cycle less.
  std::uint64_t cycles_in(const sc_core::sc_time& t) const {
    const double tolerance = 2.0 * sc_core::sc_get_time_resolution().to_seconds();
    return static_cast<std::uint64_t>((t.to_seconds() + tolerance) * mhz * 1e6);
  }
};

}  // namespace lensvp::models
