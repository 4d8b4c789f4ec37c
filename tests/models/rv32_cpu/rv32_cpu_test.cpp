// The SystemC RV32 CPU on a router with its code RAM, a CLINT and a probe device: wfi sleeping
// in simulated time until the timer or the external interrupt, interrupt latency, access faults
// on error responses.  Each test is its own process (ctest).
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "router/router.h"
#include "rv32_cpu/clint.h"
#include "rv32_cpu/code_ram.h"
#include "rv32_cpu/rv32_cpu.h"
#include "rv32_encode.h"

using namespace lensvp;
namespace e = lensvp::rv32::enc;

namespace {

constexpr std::uint32_t kProbe = 0x10000000, kClint = 0x02000000;
constexpr unsigned t0 = 5, t1 = 6, t2 = 7, a0 = 10, a1 = 11, t3 = 28, t4 = 29, t5 = 30, t6 = 31;

// Records every write (time, value); a write at offset 4 also lowers the irq line.
struct Probe : sc_core::sc_module {
  tlm_utils::simple_target_socket<Probe> bus;
  sc_core::sc_signal<bool, sc_core::SC_MANY_WRITERS>& irq;
  std::vector<std::pair<sc_core::sc_time, std::uint32_t>> writes;
  Probe(sc_core::sc_module_name n, sc_core::sc_signal<bool, sc_core::SC_MANY_WRITERS>& line)
      : sc_module(n), bus("bus"), irq(line) {
    bus.register_b_transport(this, &Probe::b_transport);
  }
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay) {
    delay += sc_core::sc_time(10, sc_core::SC_NS);
    if (gp.get_command() == tlm::TLM_WRITE_COMMAND) {
      std::uint32_t v;
      std::memcpy(&v, gp.get_data_ptr(), 4);
      writes.emplace_back(sc_core::sc_time_stamp() + delay, v);
      if (gp.get_address() == 4) irq.write(false);
    }
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
  }
};

struct Bench {
  sc_core::sc_signal<bool, sc_core::SC_MANY_WRITERS> irq{"irq"};
  sc_core::sc_signal<bool> mtip{"mtip"}, msip{"msip"};
  models::Router router{"router"};
  models::CodeRam ram{"ram", 0x4000, models::Clock{"cpu", 50}};
  models::Clint clint{"clint", models::Clock{"mtime", 1.0}, models::Clock{"cpu", 50}};
  Probe probe{"probe", irq};
  models::Rv32Cpu cpu;
  static models::Rv32Cpu::Params params(models::Rv32Cpu::TrapStop stop) {
    models::Rv32Cpu::Params p;
    p.stop_on_trap = stop;
    p.clock = models::Clock{"cpu", 50};
    p.ram_base = 0;
    p.ram_size = 0x4000;
    return p;
  }
  explicit Bench(models::Rv32Cpu::TrapStop stop = models::Rv32Cpu::TrapStop::off) : cpu("cpu", params(stop)) {
    cpu.bus.bind(router.target);
    router.initiator.bind(ram.port);
    router.initiator.bind(clint.bus);
    router.initiator.bind(probe.bus);
    router.map(0, 0, 0x4000, "ram");
    router.map(1, kClint, models::Clint::kSize, "clint");
    router.map(2, kProbe, 0x100, "probe");
    cpu.meip.bind(irq);
    cpu.mtip.bind(mtip);
    cpu.msip.bind(msip);
    clint.mtip.bind(mtip);
    clint.msip.bind(msip);
    tlm::tlm_global_quantum::instance().set(sc_core::sc_time(1, sc_core::SC_US));
    sc_core::sc_report_handler::set_actions(sc_core::SC_WARNING, sc_core::SC_DO_NOTHING);
  }
  void put(std::uint32_t at, std::initializer_list<std::uint32_t> insns) {
    for (std::uint32_t w : insns) {
      std::memcpy(ram.data() + at, &w, 4);
      at += 4;
    }
  }
  // Trap vector at 0x200, interrupts `mie_bits` enabled, then wfi for ever at 0x100.
  void idle_with(std::uint32_t mie_bits) {
    put(0x80, {e::addi(t3, 0, 0x200), e::csrrw(0, rv32::kCsrMtvec, t3), e::lui(t4, mie_bits >> 12),
               e::addi(t4, t4, static_cast<std::int32_t>(mie_bits & 0xFFF)), e::csrrs(0, rv32::kCsrMie, t4),
               e::csrrsi(0, rv32::kCsrMstatus, 8), e::jal(0, 0x100 - 0x98)});
    put(0x100, {e::kWfi, e::jal(0, -4)});
  }
};

sc_core::sc_time cycles(int n) { return models::Clock{"cpu", 50}.cycles(n); }

}  // namespace

TEST(Rv32Cpu, WfiSleepsUntilTheClintTimerFires) {
  Bench b;
  // mtimecmp = mtime + 100 ticks (100 us at 1 MHz); the handler reports and disarms the timer.
  b.put(0, {e::lui(t0, 0x02004), e::lui(t2, 0x0200C), e::addi(t2, t2, -8), e::lw(a0, t2, 0), e::addi(a0, a0, 100),
            e::sw(0, t0, 4), e::sw(a0, t0, 0), e::jal(0, 0x80 - 0x1C)});
  b.idle_with(rv32::kMtip);
  b.put(0x200, {e::lui(t5, kProbe >> 12), e::sw(a0, t5, 0), e::addi(t6, 0, -1), e::sw(t6, t0, 4), e::kMret});
  sc_core::sc_start(sc_core::sc_time(300, sc_core::SC_US));
  ASSERT_EQ(b.probe.writes.size(), 1u) << "one timer interrupt";
  const sc_core::sc_time at = b.probe.writes[0].first;
  EXPECT_GE(at, sc_core::sc_time(100, sc_core::SC_US));
  EXPECT_LE(at, sc_core::sc_time(100, sc_core::SC_US) + cycles(20)) << at;
  EXPECT_EQ(b.probe.writes[0].second, 100u) << "mtime read 0 at reset";
  EXPECT_FALSE(b.mtip.read()) << "mtimecmp moved away";
  EXPECT_EQ(b.cpu.core().interrupts_taken(rv32::kMachineTimer), 1u);
  EXPECT_LT(b.cpu.busy_cycles(), 100u) << "the core slept in wfi";
  EXPECT_GE(b.cpu.clock().cycles(b.cpu.cycles()), sc_core::sc_time(100, sc_core::SC_US)) << "cycles count the sleep";
}

TEST(Rv32Cpu, ExternalInterruptWakesTheCoreWithinTheTrapEntry) {
  Bench b;
  b.idle_with(rv32::kMeip);
  b.put(0, {e::jal(0, 0x80)});
  // The handler acknowledges the source (the probe lowers the line) and counts.
  b.put(0x200, {e::lui(t5, kProbe >> 12), e::addi(a1, a1, 1), e::sw(a1, t5, 4), e::kMret});
  struct Raise : sc_core::sc_module {
    sc_core::sc_signal<bool, sc_core::SC_MANY_WRITERS>& irq;
    SC_HAS_PROCESS(Raise);
    Raise(sc_core::sc_module_name n, sc_core::sc_signal<bool, sc_core::SC_MANY_WRITERS>& l) : sc_module(n), irq(l) {
      SC_THREAD(run);
    }
    void run() {
      for (int k = 1; k <= 3; ++k) {
        sc_core::wait(sc_core::sc_time(50.001 * k, sc_core::SC_US) - sc_core::sc_time_stamp());
        irq.write(true);
      }
    }
  } raise("raise", b.irq);
  sc_core::sc_start(sc_core::sc_time(200, sc_core::SC_US));
  ASSERT_EQ(b.probe.writes.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(b.probe.writes[k].second, std::uint32_t(k + 1));
    EXPECT_GT(b.probe.writes[k].first, sc_core::sc_time(50.001 * (k + 1), sc_core::SC_US));
    EXPECT_LT(b.probe.writes[k].first, sc_core::sc_time(50.001 * (k + 1), sc_core::SC_US) + cycles(12));
  }
  ASSERT_EQ(b.cpu.latency_samples(), 3u);
  // Rising edge -> the handler's first instruction: the wake-up to the next cycle plus the
  // trap entry (3 cycles).
  EXPECT_GE(b.cpu.worst_latency(), cycles(3));
  EXPECT_LE(b.cpu.worst_latency(), cycles(4));
  EXPECT_EQ(b.cpu.external_interrupts(), 3u);
}

TEST(Rv32Cpu, AnErrorResponseIsAnAccessFaultNotAZero) {
  Bench b;
  // lw from an address the router does not map, sw to one; the handler reports mcause and mtval.
  b.put(0, {e::addi(t3, 0, 0x200), e::csrrw(0, rv32::kCsrMtvec, t3), e::lui(t1, 0x30000), e::addi(a0, 0, 7),
            e::lw(a0, t1, 4), e::sw(a0, t1, 8), e::kWfi});
  b.put(0x200, {e::lui(t5, kProbe >> 12), e::csrrs(t4, rv32::kCsrMcause, 0), e::sw(t4, t5, 0),
                e::csrrs(t4, rv32::kCsrMtval, 0), e::sw(t4, t5, 0), e::sw(a0, t5, 0),
                e::csrrs(t4, rv32::kCsrMepc, 0), e::addi(t4, t4, 4), e::csrrw(0, rv32::kCsrMepc, t4), e::kMret});
  sc_core::sc_start(sc_core::sc_time(50, sc_core::SC_US));
  ASSERT_EQ(b.probe.writes.size(), 6u);
  EXPECT_EQ(b.probe.writes[0].second, rv32::kLoadAccessFault);
  EXPECT_EQ(b.probe.writes[1].second, 0x30000004u);
  EXPECT_EQ(b.probe.writes[2].second, 7u) << "the faulting load wrote nothing";
  EXPECT_EQ(b.probe.writes[3].second, rv32::kStoreAccessFault);
  EXPECT_EQ(b.probe.writes[4].second, 0x30000008u);
}

TEST(Rv32Cpu, DeviceAccessesTakeTheTargetsTimeAndRamGoesThroughDmi) {
  Bench b;
  // 1000 RAM stores and loads, then one probe write: only the probe is a bus transaction.
  b.put(0, {e::addi(t0, 0, 1000), e::lui(t1, 0x2), e::sw(t0, t1, 0), e::lw(t2, t1, 0), e::addi(t0, t0, -1),
            e::bne(t0, 0, -12), e::lui(t5, kProbe >> 12), e::sw(t2, t5, 0), e::kWfi});
  sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_MS));
  ASSERT_EQ(b.probe.writes.size(), 1u);
  EXPECT_EQ(b.cpu.device_accesses(), 1u);
  // 2 + 1000 x (2 + 2 + 1 + 2) - 1 (last bne not taken) + 1 cycles, then the store (2) + 10 ns.
  const int before = 2 + 1000 * 7 - 1 + 1 + 2;
  EXPECT_EQ(b.probe.writes[0].first, cycles(before) + sc_core::sc_time(10, sc_core::SC_NS));
  EXPECT_EQ(b.cpu.instructions(), 2u + 4000u + 2u + 1u);
}

// --fail-on-trap: which exceptions end the run, and what the fault says.
namespace {
using Stop = models::Rv32Cpu::TrapStop;
// Trap vector 0x200; at 0x10 a store to an unmapped address; then the probe write at 0x40.
void store_fault_then_probe(Bench& b) {
  b.put(0, {e::addi(t3, 0, 0x200), e::csrrw(0, rv32::kCsrMtvec, t3), e::lui(t1, 0x30000), e::jal(0, 4),
            e::sw(0, t1, 8), e::jal(0, 0x40 - 0x14)});
  b.put(0x40, {e::lui(t5, kProbe >> 12), e::sw(t1, t5, 0), e::kWfi, e::jal(0, -4)});
}
// The handler skips the faulting instruction and returns (a handled exception).
void skipping_handler(Bench& b) {
  b.put(0x200, {e::csrrs(t4, rv32::kCsrMepc, 0), e::addi(t4, t4, 4), e::csrrw(0, rv32::kCsrMepc, t4), e::kMret});
}
}  // namespace

TEST(Rv32Cpu, FailOnTrapUnhandledLetsAHandledExceptionGoOn) {
  Bench b(Stop::unhandled);
  store_fault_then_probe(b);
  skipping_handler(b);
  sc_core::sc_start(sc_core::sc_time(50, sc_core::SC_US));
  EXPECT_FALSE(b.cpu.fault());
  EXPECT_EQ(b.probe.writes.size(), 1u) << "the program went on past the fault";
  EXPECT_EQ(sc_core::sc_time_stamp(), sc_core::sc_time(50, sc_core::SC_US));
}

TEST(Rv32Cpu, FailOnTrapUnhandledStopsAHandlerThatSleepsBeforeItsMret) {
  Bench b(Stop::unhandled);
  store_fault_then_probe(b);
  b.put(0x200, {e::csrrw(0, rv32::kCsrMie, 0), e::kWfi, e::jal(0, -4)});  // the shipped firmware's "stop"
  sc_core::sc_start(sc_core::sc_time(50, sc_core::SC_US));
  ASSERT_TRUE(b.cpu.fault());
  const auto& f = *b.cpu.fault();
  EXPECT_EQ(f.mcause, rv32::kStoreAccessFault);
  EXPECT_EQ(f.pc, 0x10u);
  EXPECT_EQ(f.mtval, 0x30000008u);
  EXPECT_EQ(f.cause, "store access fault");
  EXPECT_NE(f.why.find("wfi before its mret"), std::string::npos) << f.why;
  EXPECT_TRUE(b.probe.writes.empty());
  EXPECT_LT(sc_core::sc_time_stamp(), sc_core::sc_time(5, sc_core::SC_US)) << "the run stopped there";
}

TEST(Rv32Cpu, FailOnTrapUnhandledStopsAHandlerThatReturnsToTheSameFault) {
  Bench b(Stop::unhandled);
  store_fault_then_probe(b);
  b.put(0x200, {e::kMret});
  sc_core::sc_start(sc_core::sc_time(50, sc_core::SC_US));
  ASSERT_TRUE(b.cpu.fault());
  EXPECT_EQ(b.cpu.fault()->pc, 0x10u);
  EXPECT_NE(b.cpu.fault()->why.find("faulted again"), std::string::npos) << b.cpu.fault()->why;
  EXPECT_EQ(b.cpu.core().traps_taken(), 2u) << "stopped at the second, not after thousands";
}

TEST(Rv32Cpu, FailOnTrapUnhandledStopsAnExceptionInsideTheHandler) {
  Bench b(Stop::unhandled);
  store_fault_then_probe(b);
  b.put(0x200, {e::lw(t4, t1, 0), e::kMret});  // the handler touches the bad address too
  sc_core::sc_start(sc_core::sc_time(50, sc_core::SC_US));
  ASSERT_TRUE(b.cpu.fault());
  // The culprit is the first exception (the store at 0x10); the why names the handler's own.
  EXPECT_EQ(b.cpu.fault()->mcause, rv32::kStoreAccessFault);
  EXPECT_EQ(b.cpu.fault()->pc, 0x10u);
  EXPECT_NE(b.cpu.fault()->why.find("its handler faulted too (load access fault at pc 0x00000200)"), std::string::npos)
      << b.cpu.fault()->why;
}

TEST(Rv32Cpu, FailOnTrapAnyStopsAtTheFirstExceptionEvenAHandledOne) {
  Bench b(Stop::any);
  store_fault_then_probe(b);
  skipping_handler(b);
  sc_core::sc_start(sc_core::sc_time(50, sc_core::SC_US));
  ASSERT_TRUE(b.cpu.fault());
  EXPECT_EQ(b.cpu.fault()->pc, 0x10u);
  EXPECT_TRUE(b.probe.writes.empty());
}

TEST(Rv32Cpu, WithoutFailOnTrapAnUnhandledExceptionLeavesTheRunGoing) {
  Bench b;
  store_fault_then_probe(b);
  b.put(0x200, {e::csrrw(0, rv32::kCsrMie, 0), e::kWfi, e::jal(0, -4)});
  sc_core::sc_start(sc_core::sc_time(50, sc_core::SC_US));
  EXPECT_FALSE(b.cpu.fault());
  EXPECT_EQ(sc_core::sc_time_stamp(), sc_core::sc_time(50, sc_core::SC_US));
}

TEST(Rv32Cpu, ADoubleTrapStopsTheHartAfterSixteenNestedExceptions) {
  Bench b;
  store_fault_then_probe(b);
  b.put(0x200, {e::sw(0, t1, 0), e::kMret});  // the handler faults as its first act, for ever
  sc_core::sc_start(sc_core::sc_time(50, sc_core::SC_US));
  EXPECT_TRUE(b.cpu.locked_up());
  EXPECT_EQ(b.cpu.core().traps_taken(), 16u) << "stopped at the 16th, not trapping to the end";
  EXPECT_FALSE(b.cpu.fault()) << "without --fail-on-trap the run goes on";
  EXPECT_EQ(sc_core::sc_time_stamp(), sc_core::sc_time(50, sc_core::SC_US)) << "the board runs on without its CPU";
}
