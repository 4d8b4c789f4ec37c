// Speed of the RV32 core inside SystemC: a register-only loop (32-bit and compressed ALU
// instructions and a taken branch) on the Rv32Cpu with its code RAM and CLINT on a router, at
// the RC100's CPU clock (50 MHz) and quantum (one VGA line, 31.78 us).  Prints simulated
// instructions per wall second.
//   build/bench_rv32 [SIMULATED_SECONDS] [plain|protect|watch|itrace|coverage] [reg|mem]
// MODE: what the debugging and tracing features cost - plain (none: the default), protect
// (memory protection's permission table), watch (one watchpoint, never hit), itrace (every
// instruction formatted into a trace to /dev/null), coverage (counted per pc).  LOOP mem adds
// a load and a store to the RAM to each iteration (the memory path the first two change).
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "router/router.h"
#include "rv32_cpu/clint.h"
#include "rv32_cpu/code_ram.h"
#include "rv32_cpu/coverage.h"
#include "rv32_cpu/instruction_trace.h"
#include "rv32_cpu/rv32_cpu.h"

#include <fstream>
#include <memory>
#include <string>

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
  const std::string mode = argc > 2 ? argv[2] : "plain", loop = argc > 3 ? argv[3] : "reg";
  if (!(mode == "plain" || mode == "protect" || mode == "watch" || mode == "itrace" || mode == "coverage") ||
      !(loop == "reg" || loop == "mem") || !(seconds > 0)) {
    std::fprintf(stderr, "bench_rv32 [SECONDS > 0] [plain|protect|watch|itrace|coverage] [reg|mem]\n");
    return 2;
  }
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
  if (loop == "mem") {
    w32(0x70002803);  // lw a6, 0x700(zero)
    w32(0x71002223);  // sw a6, 0x704(zero)
  }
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

  std::ofstream sink("/dev/null");
  std::unique_ptr<rv32::InstructionTrace> itrace;
  std::unique_ptr<rv32::Coverage> coverage;
  rv32::Core& core = cpu.core();
  if (mode == "protect") core.set_ram_permissions(std::vector<std::uint8_t>(0x2000 / 4, 7));
  if (mode == "watch") core.add_watchpoint({0x1000, 4, true, true});
  if (mode == "itrace") {
    itrace = std::make_unique<rv32::InstructionTrace>(sink, nullptr, cpu_clock.period().to_seconds() * 1e6, 0,
                                                      ~std::uint64_t(0), ~std::uint64_t(0));
    core.on_retire = [&](std::uint32_t pc, const rv32::Core::Decoded& d) { itrace->retired(core, pc, d); };
  }
  if (mode == "coverage") {
    coverage = std::make_unique<rv32::Coverage>(0, 0x2000);
    core.on_retire = [&](std::uint32_t pc, const rv32::Core::Decoded&) { coverage->count(pc); };
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  sc_core::sc_start(sc_core::sc_time(seconds, sc_core::SC_SEC));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_s = double(std::clock() - c0) / CLOCKS_PER_SEC;  // the same on a loaded machine
  const double n = double(cpu.instructions());
  std::printf("rv32 %s loop, %s: %.0f instructions in %.3f s simulated, %.3f s wall: %.1f M instructions/s "
              "(%.1f per CPU second; %.2fx real time at %.0f MHz, CPI %.2f)\n",
              loop == "mem" ? "memory" : "register", mode.c_str(), n, seconds, wall, n / wall / 1e6, n / cpu_s / 1e6, seconds / wall, cpu_clock.mhz, double(cpu.cycles()) / n);
  return 0;
}
