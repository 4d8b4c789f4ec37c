#include "rv32_cpu/rv32_cpu.h"
#include "common/hex.h"
#include "common/report_limit.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <iomanip>
#include <sstream>

namespace lensvp::models {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the core reads the RAM's bytes as little-endian words");

namespace {
const char* const kMsgId = "lensvp/rv32_cpu";

const char* exception_name(std::uint32_t cause) {
  switch (cause) {
    case rv32::kInterruptBit | rv32::kMachineExternal: return "machine external interrupt";
    case rv32::kInterruptBit | rv32::kMachineTimer: return "machine timer interrupt";
    case rv32::kInterruptBit | rv32::kMachineSoftware: return "machine software interrupt";
    case rv32::kFetchMisaligned: return "instruction address misaligned";
    case rv32::kFetchAccessFault: return "instruction access fault";
    case rv32::kIllegalInstruction: return "illegal instruction";
    case rv32::kBreakpoint: return "breakpoint (ebreak)";
    case rv32::kLoadMisaligned: return "load address misaligned";
    case rv32::kLoadAccessFault: return "load access fault";
    case rv32::kStoreMisaligned: return "store address misaligned";
    case rv32::kStoreAccessFault: return "store access fault";
    case rv32::kEcallFromM: return "environment call (ecall)";
    default: return "exception";
  }
}
}  // namespace

std::string Rv32Cpu::cause_name(std::uint32_t mcause) { return exception_name(mcause); }

Rv32Cpu::Rv32Cpu(sc_core::sc_module_name name, const Params& p)
    : sc_module(name), bus("bus"), meip("meip"), mtip("mtip"), msip("msip"), p_(p), core_(*this, p.timing) {
  bus.register_invalidate_direct_mem_ptr(this, &Rv32Cpu::invalidate_direct_mem_ptr);
  core_.on_trap = [this](std::uint32_t cause, std::uint64_t cycle) { on_trap(cause, cycle); };
  core_.on_mret = [this] { on_mret(); };
  SC_THREAD(run);
  SC_METHOD(meip_rose);
  sensitive << meip.pos();
  dont_initialize();
}

void Rv32Cpu::start_of_simulation() { qk_.reset(); }

void Rv32Cpu::end_of_simulation() {
  if (traps_ > std::uint64_t(max_reports_of_a_kind())) {
    std::ostringstream m;
    m << name() << ": " << traps_ << " exceptions in all (the first " << max_reports_of_a_kind()
      << " reported; the last " << exception_name(last_trap_.cause) << " at pc " << hex32(last_trap_.pc) << ")";
    SC_REPORT_WARNING(kReportCountId, m.str().c_str());
  }
  if (gdb_) gdb_->exited(0);
}

void Rv32Cpu::acquire_dmi() {
  tlm::tlm_generic_payload gp;
  gp.set_command(tlm::TLM_READ_COMMAND);
  gp.set_address(p_.ram_base);
  tlm::tlm_dmi dmi;
  const std::uint64_t last = std::uint64_t(p_.ram_base) + p_.ram_size - 1;
  if (p_.ram_size == 0 || !bus->get_direct_mem_ptr(gp, dmi) || !dmi.is_read_write_allowed() ||
      dmi.get_start_address() > p_.ram_base || dmi.get_end_address() < last) {
    std::ostringstream m;
    m << name() << ": no read/write DMI for the RAM at 0x" << std::hex << p_.ram_base << " (" << std::dec
      << p_.ram_size << " bytes): the core fetches from DMI only";
    SC_REPORT_ERROR(kMsgId, m.str().c_str());
    return;
  }
  core_.set_ram(dmi.get_dmi_ptr() + (p_.ram_base - dmi.get_start_address()), p_.ram_base, p_.ram_size);
  dmi_ok_ = true;
}

void Rv32Cpu::invalidate_direct_mem_ptr(sc_dt::uint64 start, sc_dt::uint64 end) {
  if (end < p_.ram_base || start > std::uint64_t(p_.ram_base) + p_.ram_size - 1) return;
  dmi_ok_ = false;
  core_.halt();  // the run loop asks again before the next instruction
}

std::uint64_t Rv32Cpu::cycle_at(const sc_core::sc_time& t) const {
  std::uint64_t c = p_.clock.cycles_in(t);
  const sc_core::sc_time tolerance = 2 * sc_core::sc_get_time_resolution();
  while (p_.clock.cycles(c) + tolerance < t) ++c;
  return c;
}

void Rv32Cpu::sync() {
  const sc_core::sc_time t = p_.clock.cycles(core_.cycles()), now = sc_core::sc_time_stamp();
  qk_.set(t > now ? t - now : sc_core::SC_ZERO_TIME);
  qk_.sync();
}

void Rv32Cpu::sample_lines() {
  core_.set_pending(rv32::kMeip, meip.read());
  core_.set_pending(rv32::kMtip, mtip.read());
  core_.set_pending(rv32::kMsip, msip.read());
}

void Rv32Cpu::sleep() {
  if (!slept_) {
    slept_ = true;
    if (on_first_wfi) on_first_wfi();
  }
  if (p_.stop_on_trap != TrapStop::off && in_exception_handler()) {
    stop_on(last_trap_, "the exception handler stopped the firmware (wfi before its mret)");
    return;
  }
  if (on_sleep_state) on_sleep_state(true, p_.clock.cycles(core_.cycles()));
  sample_lines();
  while (!core_.interrupt_pending()) {
    sc_core::wait(meip.value_changed_event() | mtip.value_changed_event() | msip.value_changed_event());
    sample_lines();
  }
  const std::uint64_t wake = std::max(core_.cycles(), cycle_at(sc_core::sc_time_stamp()));
  sleep_cycles_ += wake - core_.cycles();
  core_.set_cycles(wake);
  awake_since_ = wake;
  interrupts_at_wake_ = interrupts_taken();
  if (on_sleep_state) on_sleep_state(false, p_.clock.cycles(wake));
}

void Rv32Cpu::meip_rose() {
  if (latency_open_) return;
  latency_open_ = true;
  raised_at_ = sc_core::sc_time_stamp();
}

bool Rv32Cpu::in_exception_handler() const {
  return std::any_of(open_handlers_.begin(), open_handlers_.end(),
                     [](std::uint32_t cause) { return !(cause & rv32::kInterruptBit); });
}

std::optional<std::uint32_t> Rv32Cpu::handler_cause() const {
  if (open_handlers_.empty()) return std::nullopt;
  return open_handlers_.back();
}

void Rv32Cpu::on_mret() {
  if (!open_handlers_.empty()) open_handlers_.pop_back();
  instret_at_mret_ = core_.instructions();
}

void Rv32Cpu::stop_on(const Trap& trap, const std::string& why) {
  if (fault_) return;
  fault_ = Fault{trap.cause,  trap.pc, trap.mtval, trap.ra, exception_name(trap.cause),
                 trap.detail, why,     p_.clock.cycles(core_.cycles())};
  core_.halt();  // the run loop stops the simulation once the core's time is synchronised
}

void Rv32Cpu::on_trap(std::uint32_t cause, std::uint64_t cycle) {
  const bool nested = in_exception_handler();
  if (open_handlers_.size() < 64) open_handlers_.push_back(cause);
  if (cause == (rv32::kInterruptBit | rv32::kMachineExternal)) {
    if (!latency_open_) return;
    latency_open_ = false;
    const sc_core::sc_time at = p_.clock.cycles(cycle);
    const sc_core::sc_time lat = at > raised_at_ ? at - raised_at_ : sc_core::SC_ZERO_TIME;
    latency_worst_ = std::max(latency_worst_, lat);
    latency_sum_ += lat;
    ++latency_n_;
    return;
  }
  if (cause & rv32::kInterruptBit) return;
  std::uint32_t mepc = 0, mtval = 0;
  core_.read_csr(rv32::kCsrMepc, mepc);
  core_.read_csr(rv32::kCsrMtval, mtval);
  ++traps_;
  const Trap before = last_trap_;
  last_trap_ = {cause, mepc, mtval, core_.reg(1), ""};
  if (core_.last_denial() && (cause == rv32::kLoadAccessFault || cause == rv32::kStoreAccessFault ||
                              cause == rv32::kFetchAccessFault)) {
    last_trap_.detail = describe_denial ? describe_denial(*core_.last_denial()) : std::string("memory protection");
    core_.clear_denial();
  }
  if (!nested) outer_exception_ = last_trap_;
  if (p_.stop_on_trap == TrapStop::any) {
    stop_on(last_trap_, "--fail-on-trap=any: every exception ends the run");
  } else if (p_.stop_on_trap == TrapStop::unhandled) {
    if (nested) {  // the culprit is the first exception; its handler could not run
      stop_on(outer_exception_,
              std::string("its handler faulted too (") + exception_name(cause) + " at pc " + hex32(mepc) + ")");
    }
    else if (traps_ > 1 && before.cause == cause && before.pc == mepc && core_.instructions() <= instret_at_mret_ + 1)
      stop_on(last_trap_, "the handler returned to the instruction, which faulted again");
  }
  // A handler that cannot even save its registers (its stack gone) faults again at every entry:
  // after kMaxNestedExceptions of them without an mret the hart stops, as in the critical-error
  // state of RISC-V's double-trap extension (Smdbltrp), instead of trapping for the rest of the run.
  if (!locked_up_ && std::size_t(std::count_if(open_handlers_.begin(), open_handlers_.end(), [](std::uint32_t c) {
        return !(c & rv32::kInterruptBit);
      })) >= kMaxNestedExceptions) {
    locked_up_ = true;
    core_.halt();
    std::ostringstream m;
    m << name() << ": " << kMaxNestedExceptions << " nested exceptions without an mret (the handler itself faults: "
      << "a double trap), the core stops here, as a hart's critical-error state; the first was "
      << exception_name(outer_exception_.cause) << " at pc " << hex32(outer_exception_.pc);
    SC_REPORT_WARNING(kMsgId, m.str().c_str());
  }
  // The first few each say where; a storm after them is one counted line at the end (834,000
  // warnings made a run 40 times slower and drowned what mattered).
  if (traps_ > std::uint64_t(max_reports_of_a_kind())) return;
  std::ostringstream m;
  m << name() << ": " << exception_name(cause) << " at pc " << hex32(mepc) << ", mtval " << hex32(mtval);
  if (!last_trap_.detail.empty()) m << " (" << last_trap_.detail << ")";
  if (traps_ == std::uint64_t(max_reports_of_a_kind())) m << " (further traps counted, not reported)";
  SC_REPORT_WARNING(kMsgId, m.str().c_str());
}

bool Rv32Cpu::access(tlm::tlm_command cmd, std::uint32_t addr, unsigned size, std::uint32_t& value,
                     std::uint64_t& cycles) {
  unsigned char data[4];
  for (int i = 0; i < 4; ++i) data[i] = static_cast<unsigned char>(value >> (8 * i));
  tlm::tlm_generic_payload gp;
  gp.set_command(cmd);
  gp.set_address(addr);
  gp.set_data_ptr(data);
  gp.set_data_length(size);
  gp.set_streaming_width(size);
  gp.set_byte_enable_ptr(nullptr);
  gp.set_dmi_allowed(false);
  gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  const sc_core::sc_time now = sc_core::sc_time_stamp(), issue = p_.clock.cycles(cycles);
  sc_core::sc_time delay = issue > now ? issue - now : sc_core::SC_ZERO_TIME;
  const sc_core::sc_time at = now + delay;
  bus->b_transport(gp, delay);
  ++device_accesses_;
  if (cmd == tlm::TLM_READ_COMMAND) {
    value = 0;
    for (unsigned i = 0; i < size; ++i) value |= std::uint32_t(data[i]) << (8 * i);
  }
  const bool ok = gp.is_response_ok();
  if (on_device_access) on_device_access(Access{at, cmd == tlm::TLM_WRITE_COMMAND, addr, value, size, ok, now + delay});
  // The access is over at now + delay: synchronise there, and one delta more, so that the
  // interrupt lines the access changed (an acknowledge, a new mtimecmp: their processes run at
  // that time) are seen before the next instruction.
  const sc_core::sc_time done = sc_core::sc_time_stamp() + delay;
  cycles = std::max(cycles, cycle_at(done));
  qk_.set(delay);
  qk_.sync();
  sc_core::wait(sc_core::SC_ZERO_TIME);
  sample_lines();
  return ok;
}

bool Rv32Cpu::load(std::uint32_t addr, unsigned size, std::uint32_t& value, std::uint64_t& cycles) {
  value = 0;
  return access(tlm::TLM_READ_COMMAND, addr, size, value, cycles);
}

bool Rv32Cpu::store(std::uint32_t addr, unsigned size, std::uint32_t value, std::uint64_t& cycles) {
  return access(tlm::TLM_WRITE_COMMAND, addr, size, value, cycles);
}

std::size_t Rv32Cpu::debug_read(std::uint32_t addr, std::uint8_t* out, std::size_t len) {
  if (core_.ram() && core_.ram_contains(addr, static_cast<std::uint32_t>(len))) {
    std::memcpy(out, core_.ram() + (addr - core_.ram_base()), len);
    return len;
  }
  tlm::tlm_generic_payload gp;
  gp.set_command(tlm::TLM_READ_COMMAND);
  gp.set_address(addr);
  gp.set_data_ptr(out);
  gp.set_data_length(static_cast<unsigned int>(len));
  gp.set_streaming_width(static_cast<unsigned int>(len));
  return bus->transport_dbg(gp);
}

std::size_t Rv32Cpu::debug_write(std::uint32_t addr, const std::uint8_t* in, std::size_t len) {
  if (core_.ram() && core_.ram_contains(addr, static_cast<std::uint32_t>(len))) {
    std::memcpy(core_.ram() + (addr - core_.ram_base()), in, len);
    core_.invalidate_decoded();
    return len;
  }
  std::vector<std::uint8_t> buf(in, in + len);
  tlm::tlm_generic_payload gp;
  gp.set_command(tlm::TLM_WRITE_COMMAND);
  gp.set_address(addr);
  gp.set_data_ptr(buf.data());
  gp.set_data_length(static_cast<unsigned int>(len));
  gp.set_streaming_width(static_cast<unsigned int>(len));
  return bus->transport_dbg(gp);
}

bool Rv32Cpu::read_register(unsigned n, std::uint32_t& v) {
  if (n < 32) {
    v = core_.reg(n);
    return true;
  }
  if (n == 32) {
    v = core_.pc();
    return true;
  }
  return n >= 65 && n < 65 + 4096 && core_.read_csr(n - 65, v);
}

bool Rv32Cpu::write_register(unsigned n, std::uint32_t v) {
  if (n < 32) {
    core_.set_reg(n, v);
    return true;
  }
  if (n == 32) {
    core_.set_pc(v & ~1u);
    return true;
  }
  return n >= 65 && n < 65 + 4096 && core_.write_csr(n - 65, v);
}

void Rv32Cpu::set_breakpoint(std::uint32_t addr, bool on) {
  if (on)
    core_.add_breakpoint(addr);
  else
    core_.remove_breakpoint(addr);
}

bool Rv32Cpu::set_watchpoint(rv32::WatchKind kind, std::uint32_t addr, std::uint32_t len, bool on) {
  const rv32::Core::Watchpoint w{addr, len, kind != rv32::WatchKind::write, kind != rv32::WatchKind::read};
  return on ? core_.add_watchpoint(w) : core_.remove_watchpoint(w);
}

std::string Rv32Cpu::monitor_help() {
  return "monitor commands:\n"
         "  cpu             the core: pc, instructions, cycles, traps, interrupts, latency\n"
         "  reset-counters  zero the core's counters of traps, device accesses and interrupt latency\n" +
         (on_monitor ? on_monitor("help") : std::string());
}

std::string Rv32Cpu::monitor(const std::string& command) {
  std::ostringstream m;
  if (command == "help") return monitor_help();
  if (command == "cpu") {
    m << "pc " << hex32(core_.pc()) << ", " << instructions()
      << " instructions, " << cycles() << " cycles (" << busy_cycles() << " not in wfi) at " << p_.clock.mhz << " MHz, "
      << traps_ << " exceptions, " << external_interrupts() << " external interrupts, " << device_accesses()
      << " device accesses, interrupt latency worst " << worst_latency().to_seconds() * 1e9 << " ns\n";
    if (traps_)
      m << "last exception: " << exception_name(last_trap_.cause) << " at pc " << hex32(last_trap_.pc) << ", mtval "
        << hex32(last_trap_.mtval) << "\n";
    return m.str();
  }
  if (command == "reset-counters") {
    traps_ = device_accesses_ = latency_n_ = 0;
    latency_worst_ = latency_sum_ = sc_core::SC_ZERO_TIME;
    return "the core's counters of exceptions, device accesses and interrupt latency are zero\n";
  }
  return on_monitor ? on_monitor(command) : std::string();
}

namespace {
// The signal gdb is told for an exception (its own numbers, gdb_stub.h).
int signal_of(std::uint32_t cause) {
  switch (cause) {
    case rv32::kFetchAccessFault: case rv32::kLoadAccessFault: case rv32::kStoreAccessFault:
      return rv32::GdbStub::kSigsegv;
    case rv32::kFetchMisaligned: case rv32::kLoadMisaligned: case rv32::kStoreMisaligned: return rv32::GdbStub::kSigbus;
    case rv32::kIllegalInstruction: return rv32::GdbStub::kSigill;
    default: return rv32::GdbStub::kSigtrap;  // ebreak
  }
}
}  // namespace

void Rv32Cpu::debug_stop(const rv32::GdbStub::StopReason& why) {
  if (!gdb_ || mode_ == Mode::free) return;
  switch (gdb_->stopped(*this, why)) {
    case rv32::GdbStub::Resume::run: mode_ = Mode::run; break;
    case rv32::GdbStub::Resume::step: mode_ = Mode::step; break;
    case rv32::GdbStub::Resume::detach:
      mode_ = Mode::free;
      core_.clear_breakpoints();
      core_.clear_watchpoints();
      core_.set_stop_on_exception(false);
      break;
    case rv32::GdbStub::Resume::kill:
      mode_ = Mode::free;
      core_.clear_breakpoints();
      SC_REPORT_INFO(kMsgId, "gdb killed the run");
      sc_core::sc_stop();
      sc_core::wait();  // never resumed
      break;
  }
  if (why.swbreak && mode_ == Mode::run) core_.resume_over_breakpoint();
  if (why.watch) core_.resume_over_watchpoint();  // (gdb steps over it itself; harmless then)
}

// An exception the core stopped at for gdb: resumed with the signal (gdb's "pass", the default
// for SIGSEGV, SIGBUS, SIGILL), the firmware's trap handler takes it; without it, the
// instruction runs again (the debugger may have fixed what it needed), except an ebreak,
// which is stepped over as a breakpoint is.
void Rv32Cpu::exception_stop() {
  const rv32::Core::PendingException e = *core_.pending_exception();
  rv32::GdbStub::StopReason why;
  why.signal = signal_of(e.cause);
  debug_stop(why);
  if (mode_ == Mode::free || gdb_->resume_signal() != 0) {
    core_.deliver_exception();
  } else if (e.cause == rv32::kBreakpoint) {
    core_.discard_exception();
    std::uint16_t lo = 0;
    debug_read(core_.pc(), reinterpret_cast<std::uint8_t*>(&lo), 2);
    core_.set_pc(core_.pc() + ((lo & 3) == 3 ? 4 : 2));
  } else {
    core_.discard_exception();
  }
}

void Rv32Cpu::run() {
  acquire_dmi();
  core_.reset(p_.reset_pc);
  if (gdb_ && gdb_->wait_for_client()) {
    core_.set_stop_on_exception(true);  // exceptions stop at the faulting instruction for gdb
    debug_stop(rv32::GdbStub::StopReason{});
  } else if (gdb_) {  // interrupted while waiting: no debugger; the run stops at once, as interrupted
    mode_ = Mode::free;
    SC_REPORT_INFO(kMsgId, "interrupted while waiting for gdb");
    sc_core::sc_stop();
    sc_core::wait();  // never resumed
  } else {
    mode_ = Mode::free;
  }
  for (;;) {
    if (!dmi_ok_) acquire_dmi();
    sample_lines();
    rv32::Core::Stop s;
    if (mode_ == Mode::step) {
      s = core_.step();
    } else {
      const sc_core::sc_time now = sc_core::sc_time_stamp();
      std::uint64_t limit = cycle_at(now + tlm::tlm_global_quantum::instance().compute_local_quantum());
      if (limit <= core_.cycles()) limit = core_.cycles() + 1;
      s = core_.run(limit);
    }
    sync();
    if (s == rv32::Core::Stop::wfi) sleep();
    if (p_.hang_after > sc_core::SC_ZERO_TIME && !hang_ &&
        p_.clock.cycles(core_.cycles() - awake_since_) >= p_.hang_after) {
      hang_ = Hang{core_.pc(), core_.reg(1), handler_cause(), interrupts_taken() - interrupts_at_wake_,
                   p_.clock.cycles(core_.cycles() - awake_since_), p_.clock.cycles(core_.cycles())};
      sc_core::sc_stop();
      sc_core::wait();  // never resumed
    }
    if (locked_up_ && !fault_) {
      if (on_sleep_state) on_sleep_state(true, p_.clock.cycles(core_.cycles()));
      sc_core::wait(stopped_for_good_);  // never notified: the board runs on without its CPU
    }
    if (fault_) {  // --fail-on-trap: the board reports it; nothing runs after it
      sc_core::sc_stop();
      sc_core::wait();  // never resumed
    }
    if (s == rv32::Core::Stop::exception) {
      exception_stop();
    } else if (s == rv32::Core::Stop::watchpoint) {
      const rv32::Core::WatchHit& h = *core_.watch_hit();
      rv32::GdbStub::StopReason why;
      why.watch = h.watch.on_read && h.watch.on_write ? rv32::WatchKind::access
                  : h.watch.on_read                   ? rv32::WatchKind::read
                                                      : rv32::WatchKind::write;
      why.watch_addr = h.addr;
      debug_stop(why);
    } else if (s == rv32::Core::Stop::breakpoint) {
      rv32::GdbStub::StopReason why;
      why.swbreak = true;
      debug_stop(why);
    } else if (mode_ == Mode::step) {
      debug_stop(rv32::GdbStub::StopReason{});
    } else if (mode_ == Mode::run && gdb_->interrupt_requested()) {
      rv32::GdbStub::StopReason why;
      why.signal = rv32::GdbStub::kSigint;
      debug_stop(why);
    }
  }
}

void Rv32Cpu::declare_params(params::ParamTree& t, const std::string& prefix) {
  t.real(prefix + ".mhz", 1.0, 1000.0, 50.0, "MHz", "rv32 image: the RV32 core's clock");
  t.flag(prefix + ".memory_protection", true,
         "rv32 image: the RAM's permissions from the ELF's segment flags and a stack guard (false: all RWX)");
}

void Rv32Cpu::publish(nlohmann::json& out) const {
  out["instructions"] = instructions();
  out["cycles"] = cycles();
  out["busy_cycles"] = busy_cycles();
  out["device_accesses"] = device_accesses();
  out["external_interrupts"] = external_interrupts();
  out["irq_latency_samples"] = latency_samples();
  out["traps"] = traps_;
  out["locked_up"] = locked_up_;
  if (traps_) {
    out["last_trap"] = {{"cause", exception_name(last_trap_.cause)}, {"mcause", last_trap_.cause},
                        {"pc", hex32(last_trap_.pc)}, {"mtval", hex32(last_trap_.mtval)}};
  } else {
    out["last_trap"] = nullptr;
  }
}

}  // namespace lensvp::models
