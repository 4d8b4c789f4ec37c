// The RV32IMC hart, machine mode only: decoder, executor, CSRs and traps in plain C++ (no
// SystemC).  Memory is two things: the RAM the core reaches directly (instruction fetch and
// data; the SystemC wrapper hands in its DMI pointer) and a Bus for everything else (devices,
// each access may fault).  Time is the core's cycle count at the CPU clock (CycleTable);
// the wrapper turns cycles into simulated time.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace lensvp::rv32 {

// Cycles per instruction class, CPU clock (models/rv32_cpu/README.md: the table).
struct CycleTable {
  unsigned alu = 1;           // op, op-imm, lui, auipc, fence
  unsigned load = 2;          // RAM; a device access adds the bus's cycles
  unsigned store = 2;
  unsigned branch = 1;        // not taken
  unsigned branch_taken = 2;  // the fetch restarts
  unsigned jump = 2;          // jal, jalr
  unsigned mul = 1;           // mul, mulh, mulhsu, mulhu
  unsigned div = 34;          // div, divu, rem, remu: a bit per cycle, plus 2
  unsigned csr = 1;
  unsigned mret = 2;
  unsigned wfi = 1;
  unsigned trap = 3;          // exception or interrupt entry: flush, mepc/mcause, fetch at mtvec
};

// mcause exception codes (privileged spec, table 3.6).
enum Exception : std::uint32_t {
  kFetchMisaligned = 0,
  kFetchAccessFault = 1,
  kIllegalInstruction = 2,
  kBreakpoint = 3,
  kLoadMisaligned = 4,
  kLoadAccessFault = 5,
  kStoreMisaligned = 6,
  kStoreAccessFault = 7,
  kEcallFromM = 11,
};

// Interrupt codes and their mip/mie bits.
enum Interrupt : std::uint32_t { kMachineSoftware = 3, kMachineTimer = 7, kMachineExternal = 11 };
constexpr std::uint32_t kMsip = 1u << kMachineSoftware, kMtip = 1u << kMachineTimer, kMeip = 1u << kMachineExternal;
constexpr std::uint32_t kInterruptBit = 0x80000000u;

// mstatus fields (M mode only: MPP reads 3).
constexpr std::uint32_t kMstatusMie = 1u << 3, kMstatusMpie = 1u << 7, kMstatusMpp = 3u << 11;

// CSR numbers.
enum Csr : std::uint32_t {
  kCsrMstatus = 0x300, kCsrMisa = 0x301, kCsrMie = 0x304, kCsrMtvec = 0x305,
  kCsrMscratch = 0x340, kCsrMepc = 0x341, kCsrMcause = 0x342, kCsrMtval = 0x343, kCsrMip = 0x344,
  kCsrMcycle = 0xB00, kCsrMinstret = 0xB02, kCsrMcycleh = 0xB80, kCsrMinstreth = 0xB82,
  kCsrCycle = 0xC00, kCsrInstret = 0xC02, kCsrCycleh = 0xC80, kCsrInstreth = 0xC82,
  kCsrMvendorid = 0xF11, kCsrMarchid = 0xF12, kCsrMimpid = 0xF13, kCsrMhartid = 0xF14,
};
constexpr std::uint32_t kMisaRv32imc = (1u << 30) | (1u << ('I' - 'A')) | (1u << ('M' - 'A')) | (1u << ('C' - 'A'));

// Accesses outside the RAM.  `cycles` is the core's cycle count when the access issues; the bus
// adds the cycles it takes.  false: the bus answered with an error (the core takes an access
// fault).
class Bus {
 public:
  virtual ~Bus() = default;
  virtual bool load(std::uint32_t addr, unsigned size, std::uint32_t& value, std::uint64_t& cycles) = 0;
  virtual bool store(std::uint32_t addr, unsigned size, std::uint32_t value, std::uint64_t& cycles) = 0;
};

class Core {
 public:
  enum class Stop {
    limit,       // the cycle limit was reached
    wfi,         // wfi with nothing pending: the wrapper sleeps until an interrupt is pending
    breakpoint,  // pc reached a debugger breakpoint (not executed)
    step,        // one instruction done (step())
    halted,      // halt() was called (from a bus callback or a debugger)
    watchpoint,  // an access hit a watchpoint (not done: pc is the accessing instruction)
    exception,   // stop_on_exception: an exception is pending (not taken: pc is the faulting instruction)
  };

  Core(Bus& bus, CycleTable timing = {});

  // The directly reachable RAM (little endian, `size` bytes at `base`); fetch works only here.
  void set_ram(std::uint8_t* data, std::uint32_t base, std::uint32_t size);
  void reset(std::uint32_t pc);

  // Runs until cycles() >= cycle_limit or a Stop.  At least one instruction unless a
  // breakpoint is at pc (and the core is not resuming from it).
  Stop run(std::uint64_t cycle_limit);
  Stop step();  // one instruction (or the entry of a trap that is pending)
  void halt() { halt_ = true; limit_ = 0; }

  // Interrupt lines into mip (MEIP, MTIP, MSIP): the wrapper's view of the pins.
  void set_pending(std::uint32_t bit, bool level);
  bool interrupt_pending() const { return (mip_ & mie_) != 0; }  // wakes wfi
  bool interrupt_enabled_pending() const { return (mstatus_ & kMstatusMie) && interrupt_pending(); }

  // Debugger: breakpoints on pc, registers, memory through the RAM (the wrapper handles devices).
  void add_breakpoint(std::uint32_t pc);
  void remove_breakpoint(std::uint32_t pc);
  void clear_breakpoints() { breakpoints_.clear(); }
  void resume_over_breakpoint() { skip_bp_ = true; }

  // Watchpoints (a debugger's Z2/Z3/Z4): a load (read) or store (write) overlapping
  // [addr, addr + len) stops the core before the access.  None set: no cost on the memory path.
  struct Watchpoint {
    std::uint32_t addr = 0, len = 0;
    bool on_read = false, on_write = false;
  };
  struct WatchHit {
    Watchpoint watch;
    std::uint32_t addr = 0;  // the access's address
    bool write = false;
  };
  bool add_watchpoint(const Watchpoint& w);  // false: too many (kMaxWatchpoints)
  bool remove_watchpoint(const Watchpoint& w);
  void clear_watchpoints();
  const std::optional<WatchHit>& watch_hit() const { return watch_hit_; }
  void resume_over_watchpoint();  // the instruction at pc does its access unwatched, once
  static constexpr std::size_t kMaxWatchpoints = 8;

  // Exceptions for a debugger: with stop_on_exception, an exception stops the core before its
  // trap (Stop::exception; pc, registers and memory as the faulting instruction found them);
  // deliver_exception() then takes the trap, discard_exception() forgets it (the instruction
  // runs again when resumed).
  struct PendingException {
    std::uint32_t cause = 0, tval = 0;
  };
  void set_stop_on_exception(bool on) { stop_on_exception_ = on; }
  const std::optional<PendingException>& pending_exception() const { return pending_exception_; }
  void deliver_exception();
  void discard_exception() { pending_exception_.reset(); }

  // Memory protection of the RAM (a PMP-like table): what each 4-byte granule allows, kPermR |
  // kPermW | kPermX.  A load, store or fetch the table refuses is an access fault (load 5,
  // store 7, instruction 1); last_denial() says which.  Empty: everything allowed (the reset state).
  static constexpr std::uint8_t kPermR = 1, kPermW = 2, kPermX = 4;
  void set_ram_permissions(std::vector<std::uint8_t> granules);
  struct Denial {
    std::uint32_t addr = 0;
    char access = 'r';  // 'r', 'w' or 'x'
  };
  const std::optional<Denial>& last_denial() const { return last_denial_; }
  void clear_denial() { last_denial_.reset(); }

  void invalidate_decoded();  // after the RAM was written behind the core's back

  std::uint32_t reg(unsigned i) const { return x_[i & 31]; }
  void set_reg(unsigned i, std::uint32_t v) {
    if ((i & 31) != 0) x_[i & 31] = v;
  }
  std::uint32_t pc() const { return pc_; }
  void set_pc(std::uint32_t pc) { pc_ = pc; }
  // CSR access as an instruction sees it; false: no such CSR (or read-only for a write).
  bool read_csr(std::uint32_t csr, std::uint32_t& value) const;
  bool write_csr(std::uint32_t csr, std::uint32_t value);

  std::uint64_t cycles() const { return cycles_; }
  void add_cycles(std::uint64_t n) { cycles_ += n; }  // wfi sleep, set by the wrapper
  void set_cycles(std::uint64_t n) { cycles_ = n; }
  std::uint64_t instructions() const { return instret_; }
  std::uint64_t traps_taken() const { return traps_; }
  // The last trap taken: its mcause and the cycle its handler's first instruction issues.
  std::uint32_t last_trap_cause() const { return last_cause_; }
  std::uint64_t last_trap_cycle() const { return last_trap_cycle_; }
  std::uint64_t interrupts_taken(std::uint32_t code) const { return code < 32 ? irq_count_[code] : 0; }
  // Called at every trap entry (rare: not on the instruction path) with mcause and the cycle
  // the handler's first instruction issues.
  std::function<void(std::uint32_t cause, std::uint64_t cycle)> on_trap;
  // Called at every mret (rare), before it returns to mepc.
  std::function<void()> on_mret;

  bool ram_contains(std::uint32_t addr, std::uint32_t len) const {
    return addr - ram_base_ < ram_size_ && len <= ram_size_ - (addr - ram_base_);
  }
  std::uint8_t* ram() { return ram_; }
  std::uint32_t ram_base() const { return ram_base_; }
  std::uint32_t ram_size() const { return ram_size_; }

  // Decoded instruction (also used by tests): op, registers, immediate, length in bytes.
  struct Decoded {
    std::uint8_t op = 0;  // Op; 0: not decoded yet
    std::uint8_t rd = 0, rs1 = 0, rs2 = 0;
    std::int32_t imm = 0;
    std::uint8_t len = 0;
    std::uint32_t raw = 0;  // the instruction bits (mtval of an illegal instruction)
  };
  // Decodes one instruction (16-bit if the low bits are not 11); op kIllegal when it is not rv32imc/Zicsr.
  static Decoded decode(std::uint32_t insn);
  static bool is_illegal(const Decoded& d);

  // Retired instructions, for traces and coverage: called after each one with its pc and
  // decoded form (the registers already written).  Unset: the instruction loop has no hook at all.
  std::function<void(std::uint32_t pc, const Decoded& d)> on_retire;

 private:
  void take_trap(std::uint32_t cause, std::uint32_t tval);
  bool take_interrupt();
  void update_irq_armed();
  bool execute(const Decoded& d);  // false: stop the loop (wfi)
  bool load(std::uint32_t addr, unsigned size, bool sign, std::uint32_t& value);
  bool store(std::uint32_t addr, unsigned size, std::uint32_t value);
  bool csr_op(const Decoded& d);
  bool jump_to(std::uint32_t target);  // false: misaligned (trap taken)
  template <bool kHooked>
  Stop run_loop();
  bool checked_access(std::uint32_t addr, unsigned size, bool write);  // watchpoints, protection
  void pad_permissions();
  void invalidate_at(std::uint32_t addr, unsigned size);

  Bus& bus_;
  CycleTable t_;
  std::uint32_t x_[32] = {};
  std::uint32_t pc_ = 0, next_pc_ = 0;
  std::uint8_t* ram_ = nullptr;
  std::uint32_t ram_base_ = 0, ram_size_ = 0;
  std::vector<Decoded> decoded_;  // per halfword of the RAM
  std::vector<std::uint32_t> breakpoints_;
  std::vector<Watchpoint> watchpoints_;
  std::optional<WatchHit> watch_hit_;
  std::uint64_t skip_watch_instret_ = ~std::uint64_t(0);  // resume_over_watchpoint: at this instret, pc
  std::uint32_t skip_watch_pc_ = 0;
  std::vector<std::uint8_t> perms_;  // per 4-byte granule of the RAM; empty: no protection
  std::optional<Denial> last_denial_;
  bool mem_checks_ = false;  // watchpoints or protection: the memory path looks
  bool stop_on_exception_ = false, delivering_ = false;
  std::optional<PendingException> pending_exception_;
  bool skip_bp_ = false, halt_ = false, irq_armed_ = false, stop_wfi_ = false;
  std::uint64_t cycles_ = 0, instret_ = 0, traps_ = 0, limit_ = 0;
  std::uint64_t cycle_offset_ = 0, instret_offset_ = 0;  // mcycle/minstret writes
  std::uint32_t mstatus_ = 0, misa_ = kMisaRv32imc, mie_ = 0, mip_ = 0, mtvec_ = 0, mscratch_ = 0, mepc_ = 0,
                mcause_ = 0, mtval_ = 0;
  std::uint32_t last_cause_ = 0;
  std::uint64_t last_trap_cycle_ = 0;
  std::uint64_t irq_count_[32] = {};
};

}  // namespace lensvp::rv32
