// The RV32IMC CPU as a TLM-2.0 initiator: the hart (rv32_core.h) run in an SC_THREAD with a
// tlm_quantumkeeper.  Fetch and RAM data go through DMI into the code RAM; every other load
// or store is a b_transport on `bus` (an error response is an access fault).  The core counts
// CPU-clock cycles from reset; simulated time is cycles x the clock period, so the core runs
// ahead of SystemC time by at most a quantum and synchronises at the quantum, after each
// device access (the interrupt lines are sampled then) and in wfi, where it sleeps until an
// interrupt is pending.  Optional GDB stub (gdb_stub.h) controls it.
#pragma once

#include "common/published.h"

#include "common/params.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/tlm_quantumkeeper.h>

#include "common/clock.h"
#include "rv32_cpu/gdb_stub.h"
#include "rv32_cpu/rv32_core.h"

namespace lensvp::models {

class Rv32Cpu : public sc_core::sc_module, private rv32::Bus, private rv32::GdbTarget, public Published {
 public:
  // Counters and resources for --stats (`counters.<name>`).
  void publish(nlohmann::json& out) const override;
  // "<prefix>.mhz": the core's clock.
  static void declare_params(params::ParamTree& t, const std::string& prefix);
  // Which exceptions end the run (--fail-on-trap): none; those the firmware does not handle
  // (README: an exception in an exception handler, a handler that sleeps before its mret, a
  // handler that returns to the instruction that faults again); every exception.
  enum class TrapStop { off, unhandled, any };
  struct Params {
    Clock clock{"cpu", 25.175};
    rv32::CycleTable timing;
    std::uint32_t ram_base = 0, ram_size = 0;  // reached through DMI (must be granted)
    std::uint32_t reset_pc = 0;
    TrapStop stop_on_trap = TrapStop::off;
    // --fail-on-hang: the run ends when the core has not slept in wfi for this long (0: never).
    sc_core::sc_time hang_after = sc_core::SC_ZERO_TIME;
  };
  // The hang that ended the run (hang_after): where the core was, in which handler, and how
  // many interrupts it took while awake (thousands: a storm, an interrupt never acknowledged).
  struct Hang {
    std::uint32_t pc = 0, ra = 0;
    std::optional<std::uint32_t> handler;  // mcause of the handler it was in; none: not in one
    std::uint64_t interrupts = 0;
    sc_core::sc_time awake, at;  // how long it had not slept, and when
  };
  // The exception that ended the run (stop_on_trap): what, where, why it counts as unhandled.
  struct Fault {
    std::uint32_t mcause = 0, pc = 0, mtval = 0;
    std::uint32_t ra = 0;  // x1 when the exception was taken (a leaf function's caller)
    std::string cause;   // "store access fault"
    std::string detail;  // memory protection's reason ("" for none): "a stack overflow: ..."
    std::string why;    // "its handler faulted too (...)", "--fail-on-trap=any: ..."
    sc_core::sc_time at;
  };
  // One device access as the bus saw it (for traces): issue time, direction, address, value.
  struct Access {
    sc_core::sc_time at;
    bool write;
    std::uint32_t addr, value;
    unsigned size;
    bool ok;
    sc_core::sc_time done;  // when the target's response was back
  };

  tlm_utils::simple_initiator_socket<Rv32Cpu> bus;
  sc_core::sc_in<bool> meip;  // machine external interrupt (level)
  sc_core::sc_in<bool> mtip;  // machine timer interrupt (CLINT)
  sc_core::sc_in<bool> msip;  // machine software interrupt (CLINT)

  std::function<void(const Access&)> on_device_access;
  // Memory protection refused an access (core().set_ram_permissions): the board says what the
  // address is ("a stack overflow: 0x17fc is in the stack guard ...") for the trap's message.
  std::function<std::string(const rv32::Core::Denial&)> describe_denial;
  // gdb's `monitor CMD` beyond the core's own (cpu, reset-counters): the board's answer ("":
  // unknown); asked "help", the lines of its commands.
  std::function<std::string(const std::string&)> on_monitor;
  std::function<void()> on_first_wfi;  // the core went to sleep for the first time
  // Run traces: the core enters wfi (asleep) or wakes from it, at that simulated time.
  std::function<void(bool asleep, sc_core::sc_time at)> on_sleep_state;

  SC_HAS_PROCESS(Rv32Cpu);
  Rv32Cpu(sc_core::sc_module_name name, const Params& p);

  // Before the simulation starts: the debugger that controls the core (waits for it at t = 0).
  void attach_debugger(std::unique_ptr<rv32::GdbStub> stub) { gdb_ = std::move(stub); }
  rv32::GdbStub* debugger() { return gdb_.get(); }

  const std::optional<Fault>& fault() const { return fault_; }
  const std::optional<Hang>& hang() const { return hang_; }
  // The mcause of the innermost trap handler the core is in (entered, no mret yet); none: none.
  std::optional<std::uint32_t> handler_cause() const;
  bool locked_up() const { return locked_up_; }  // nested exceptions stopped the hart (README)
  static std::string cause_name(std::uint32_t mcause);  // "store access fault", "machine timer interrupt"

  rv32::Core& core() { return core_; }
  const rv32::Core& core() const { return core_; }
  const Clock& clock() const { return p_.clock; }

  std::uint64_t instructions() const { return core_.instructions(); }
  std::uint64_t cycles() const { return core_.cycles(); }            // since reset, sleep included
  std::uint64_t busy_cycles() const { return core_.cycles() - sleep_cycles_; }
  std::uint64_t device_accesses() const { return device_accesses_; }
  std::uint64_t external_interrupts() const { return core_.interrupts_taken(rv32::kMachineExternal); }
  // Interrupt latency: MEIP rising -> the handler's first instruction issuing (simulated time).
  std::uint64_t latency_samples() const { return latency_n_; }
  sc_core::sc_time worst_latency() const { return latency_worst_; }
  sc_core::sc_time mean_latency() const { return latency_n_ ? latency_sum_ / double(latency_n_) : sc_core::SC_ZERO_TIME; }
  // Debug access to the whole address map (RAM directly, devices through transport_dbg).
  std::size_t debug_read(std::uint32_t addr, std::uint8_t* out, std::size_t len);
  std::size_t debug_write(std::uint32_t addr, const std::uint8_t* in, std::size_t len);

 private:
  void run();
  void start_of_simulation() override;
  void end_of_simulation() override;
  void acquire_dmi();
  void invalidate_direct_mem_ptr(sc_dt::uint64 start, sc_dt::uint64 end);
  void sync();           // SystemC time catches up with the core's cycles
  void sample_lines();   // the interrupt pins into mip
  void sleep();          // wfi
  void meip_rose();      // SC_METHOD: starts a latency measurement
  void on_trap(std::uint32_t cause, std::uint64_t cycle);
  void on_mret();
  struct Trap {  // an exception as taken: mcause, mepc, mtval, ra, and what memory protection said
    std::uint32_t cause = 0, pc = 0, mtval = 0, ra = 0;
    std::string detail;
  };
  // Interrupts of every kind taken since reset (the hang's count is of those since the last wake-up).
  std::uint64_t interrupts_taken() const {
    return core_.interrupts_taken(rv32::kMachineExternal) + core_.interrupts_taken(rv32::kMachineTimer) +
           core_.interrupts_taken(rv32::kMachineSoftware);
  }
  void stop_on(const Trap& trap, const std::string& why);  // records `trap` as the fault and halts the core
  std::uint64_t cycle_at(const sc_core::sc_time& t) const;  // first cycle at or after t
  bool access(tlm::tlm_command cmd, std::uint32_t addr, unsigned size, std::uint32_t& value, std::uint64_t& cycles);
  void debug_stop(const rv32::GdbStub::StopReason& why);
  void exception_stop();  // Core::Stop::exception with gdb attached

  // rv32::Bus
  bool load(std::uint32_t addr, unsigned size, std::uint32_t& value, std::uint64_t& cycles) override;
  bool store(std::uint32_t addr, unsigned size, std::uint32_t value, std::uint64_t& cycles) override;
  // rv32::GdbTarget
  bool read_register(unsigned n, std::uint32_t& v) override;
  bool write_register(unsigned n, std::uint32_t v) override;
  std::size_t read_memory(std::uint32_t addr, std::uint8_t* out, std::size_t len) override { return debug_read(addr, out, len); }
  std::size_t write_memory(std::uint32_t addr, const std::uint8_t* in, std::size_t len) override {
    return debug_write(addr, in, len);
  }
  void set_breakpoint(std::uint32_t addr, bool on) override;
  bool set_watchpoint(rv32::WatchKind kind, std::uint32_t addr, std::uint32_t len, bool on) override;
  bool has_watchpoints() const override { return true; }
  std::string monitor(const std::string& command) override;
  std::string monitor_help() override;

  Params p_;
  rv32::Core core_;
  tlm_utils::tlm_quantumkeeper qk_;
  std::unique_ptr<rv32::GdbStub> gdb_;
  enum class Mode { run, step, free } mode_ = Mode::run;  // free: no debugger (any more)
  bool dmi_ok_ = false, slept_ = false;
  std::uint64_t sleep_cycles_ = 0, device_accesses_ = 0;
  bool latency_open_ = false;
  sc_core::sc_time raised_at_, latency_worst_, latency_sum_;
  std::uint64_t latency_n_ = 0;
  // Exceptions (not interrupts): how many, the last one's cause, pc and mtval.
  std::uint64_t traps_ = 0;
  Trap last_trap_;
  // Trap handlers entered and not yet returned from (true: an exception's), for stop_on_trap.
  bool in_exception_handler() const;
  std::vector<std::uint32_t> open_handlers_;  // mcause of each, innermost last
  Trap outer_exception_;                      // the exception whose handler is open outermost
  std::uint64_t awake_since_ = 0, interrupts_at_wake_ = 0;  // cycle of the last wake-up (or reset)
  std::optional<Hang> hang_;
  static constexpr std::size_t kMaxNestedExceptions = 16;
  bool locked_up_ = false;            // a double trap stopped the hart
  sc_core::sc_event stopped_for_good_;
  std::uint64_t instret_at_mret_ = ~std::uint64_t(0);
  std::optional<Fault> fault_;
};

}  // namespace lensvp::models
