// Speed of the RV32 core inside SystemC: a register-only loop (32-bit and compressed ALU
// instructions and a taken branch) on the Rv32Cpu with its code RAM and CLINT on a router, at
// the RC100's CPU clock (50 MHz) and quantum (one VGA line, 31.78 us).  Prints simulated
// instructions per wall second.   build/bench_rv32 [SIMULATED_SECONDS]
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "router/router.h"
#include "rv32_cpu/clint.h"
#include "rv32_cpu/code_ram.h"
#include "rv32_cpu/rv32_cpu.h"

using namespace lensvp;

namespace {
constexpr std::uint32_t addi(unsigned rd, unsigned rs1, int imm) {
  return (static_cast<std::uint32_t>(imm) & 0xFFF) << 20 | rs1 << 15 | rd << 7 | 0x13;
}
constexpr std::uint32_t rtype(std::uint32_t f7, unsigned rs2, unsigned rs1, unsigned f3, unsigned rd) {
  return f7 << 25 | rs2 << 20 | rs1 << 15 | f3 << 12 | rd << 7 | 0x33;
}
}  // namespace

int sc_main(int argc, char* argv[]) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 2.0;
  sc_core::sc_report_handler::set_actions("/OSCI/SystemC", sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
  const models::Clock cpu_clock{"cpu", 50.0};
  sc_core::sc_signal<bool> meip{"meip"}, mtip{"mtip"}, msip{"msip"};
  models::Router router("router");
  models::CodeRam ram("ram", 0x2000, cpu_clock);
  models::Clint clint("clint", models::Clock{"mtime", 1.0}, cpu_clock);
  models::Rv32Cpu::Params p;
  p.clock = cpu_clock;
  p.ram_size = 0x2000;
  models::Rv32Cpu cpu("cpu", p);
  cpu.bus.bind(router.target);
  router.initiator.bind(ram.port);
  router.initiator.bind(clint.bus);
  router.map(0, 0, 0x2000, "ram");
  router.map(1, 0x02000000, models::Clint::kSize, "clint");
  cpu.meip.bind(meip);
  cpu.mtip.bind(mtip);
  cpu.msip.bind(msip);
  clint.mtip.bind(mtip);
  clint.msip.bind(msip);
  tlm::tlm_global_quantum::instance().set(sc_core::sc_time(31.778, sc_core::SC_US));

  // loop: addi a0,a0,1; xor a1,a1,a0; add a2,a2,a1; sll a3,a2,a0; c.addi a5,1; c.add a1,a5;
  //       sub a4,a3,a1; bne a0,zero,loop   (a0 never wraps to 0 within a run)
  std::uint8_t* m = ram.data();
  std::size_t at = 0;
  auto w32 = [&](std::uint32_t w) { std::memcpy(m + at, &w, 4); at += 4; };
  auto w16 = [&](std::uint16_t h) { std::memcpy(m + at, &h, 2); at += 2; };
  w32(addi(10, 10, 1));
  w32(rtype(0, 10, 11, 4, 11));
  w32(rtype(0, 11, 12, 0, 12));
  w32(rtype(0, 10, 12, 1, 13));
  w16(0x0785);  // c.addi a5, 1
  w16(0x95be);  // c.add a1, a5
  w32(rtype(0x20, 11, 13, 0, 14));
  const std::int32_t back = -static_cast<std::int32_t>(at);
  const auto ub = static_cast<std::uint32_t>(back);
  w32(((ub >> 12) & 1) << 31 | ((ub >> 5) & 0x3F) << 25 | 0u << 20 | 10u << 15 | 1u << 12 | ((ub >> 1) & 0xF) << 8 |
      ((ub >> 11) & 1) << 7 | 0x63);

  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  sc_core::sc_start(sc_core::sc_time(seconds, sc_core::SC_SEC));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_s = double(std::clock() - c0) / CLOCKS_PER_SEC;  // the same on a loaded machine
  const double n = double(cpu.instructions());
  std::printf("rv32 register loop: %.0f instructions in %.3f s simulated, %.3f s wall: %.1f M instructions/s "
              "(%.1f per CPU second; %.2fx real time at %.0f MHz, CPI %.2f)\n",
              n, seconds, wall, n / wall / 1e6, n / cpu_s / 1e6, seconds / wall, cpu_clock.mhz, double(cpu.cycles()) / n);
  return 0;
}
