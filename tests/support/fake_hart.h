// A hart for the GDB stub to serve without a simulation (its tests and its fuzz target): 33
// registers (x0..x31, pc), memory as a sparse map (what was written, plus 0x1000..0x100f
// holding their own low bytes), breakpoints as a set.
#pragma once

#include <cstdint>
#include <map>
#include <set>

#include "rv32_cpu/gdb_stub.h"

namespace lensvp::test {

struct FakeHart : rv32::GdbTarget {
  std::uint32_t x[33] = {};
  std::map<std::uint32_t, std::uint8_t> mem;
  std::set<std::uint32_t> bps;
  FakeHart() {
    for (unsigned i = 1; i < 32; ++i) x[i] = 0x01010101u * i;
    x[32] = 0x1f4;
    for (std::uint32_t a = 0x1000; a < 0x1010; ++a) mem[a] = static_cast<std::uint8_t>(a);
  }
  bool read_register(unsigned n, std::uint32_t& v) override {
    if (n > 32) return false;
    v = x[n];
    return true;
  }
  bool write_register(unsigned n, std::uint32_t v) override {
    if (n > 32) return false;
    x[n] = v;
    return true;
  }
  std::size_t read_memory(std::uint32_t addr, std::uint8_t* out, std::size_t len) override {
    std::size_t n = 0;
    for (; n < len && mem.count(addr + n); ++n) out[n] = mem[addr + n];
    return n;
  }
  std::size_t write_memory(std::uint32_t addr, const std::uint8_t* in, std::size_t len) override {
    for (std::size_t n = 0; n < len; ++n) mem[addr + n] = in[n];
    return len;
  }
  void set_breakpoint(std::uint32_t addr, bool on) override {
    if (on) bps.insert(addr); else bps.erase(addr);
  }
};

}  // namespace lensvp::test
