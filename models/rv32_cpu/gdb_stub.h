// A GDB remote-serial-protocol stub for one rv32 hart (plain C++, POSIX sockets).  It listens
// on 127.0.0.1 only.  Served: ? g G p P m M, c s and C S (gdb's resume after a stop with a
// signal: the signal is dropped, a bare-metal hart has none to deliver), k D, breakpoints Z0/z0
// (Z1/z1 alike), watchpoints Z2/z2 (write) Z3/z3 (read) Z4/z4 (access) when the target has
// them, qSupported, qXfer:features:read (the rv32 target description: x0..x31, pc and the
// machine CSRs), QStartNoAckMode (from its OK on, no '+'/'-' either way), monitor commands
// (qRcmd: the target's text as console output), Ctrl-C while running; anything else answers
// the empty packet (unsupported).  The socket is read as far as it has bytes (a 4 KiB buffer);
// what follows a packet stays for the next one.
// A stop says why: T05swbreak:; at a breakpoint, T05watch:ADDR; (rwatch:, awatch:) at a
// watchpoint, otherwise S<signal> — SIGTRAP ebreak or a step, SIGINT Ctrl-C, SIGSEGV an access
// fault, SIGBUS a misaligned access, SIGILL an illegal instruction.
#pragma once

#include <csignal>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace lensvp::rv32 {

// A watchpoint's type: the number of its Z packet.
enum class WatchKind { write = 2, read = 3, access = 4 };

// What the stub needs from the simulated hart.  Register numbers are GDB's for RISC-V:
// 0..31 x0..x31, 32 pc, 65 + n CSR n.
class GdbTarget {
 public:
  virtual ~GdbTarget() = default;
  virtual bool read_register(unsigned n, std::uint32_t& v) = 0;
  virtual bool write_register(unsigned n, std::uint32_t v) = 0;
  // Bytes done (0: nothing there).  Device memory goes through debug transport: no side effects.
  virtual std::size_t read_memory(std::uint32_t addr, std::uint8_t* out, std::size_t len) = 0;
  virtual std::size_t write_memory(std::uint32_t addr, const std::uint8_t* in, std::size_t len) = 0;
  virtual void set_breakpoint(std::uint32_t addr, bool on) = 0;
  // gdb's "monitor COMMAND": the text to print (lines ending in '\n'); "" means "no such
  // command" and gdb is shown monitor_help() instead.
  virtual std::string monitor(const std::string& /*command*/) { return ""; }
  // "monitor commands: ..." ('\n'-terminated).  "" (and no command known): the target has no
  // monitor, and gdb says "Target does not support this command".
  virtual std::string monitor_help() { return ""; }
  // Watch len bytes from addr (on) or stop watching them.  false: not done — with
  // has_watchpoints() a refusal (too many, a range the hart cannot watch: gdb reports the
  // error), otherwise "no watchpoints here" (gdb is told the packet is unsupported).  A hit is
  // a stop with StopReason::watch, pc at the load or store and before it is done: gdb (riscv)
  // steps over it itself, and for a write watchpoint shows the old and the new value.
  virtual bool set_watchpoint(WatchKind /*kind*/, std::uint32_t /*addr*/, std::uint32_t /*len*/, bool /*on*/) {
    return false;
  }
  // true when set_watchpoint is implemented: its false is then an error, not "unsupported".
  virtual bool has_watchpoints() const { return false; }
};

class GdbStub {
 public:
  enum class Resume { run, step, detach, kill };
  // GDB's signal numbers (the remote protocol's, not the host's: SIGBUS is 10 there, 7 is SIGEMT).
  enum Signal { kSigint = 2, kSigill = 4, kSigtrap = 5, kSigbus = 10, kSigsegv = 11 };

  // Why the hart stopped.  signal: kSigint Ctrl-C; kSigtrap ebreak, a step, a breakpoint or a
  // watchpoint; kSigill an illegal instruction; kSigbus a misaligned access; kSigsegv an
  // access fault.
  struct StopReason {
    int signal = kSigtrap;
    bool swbreak = false;            // at a software breakpoint (T05swbreak:;)
    std::optional<WatchKind> watch;  // a watchpoint hit: T05watch:ADDR; (rwatch:, awatch:)
    std::uint32_t watch_addr = 0;    // the data address that hit it
  };

  // Binds 127.0.0.1:port (0: a free port the system picks); std::invalid_argument when it cannot.
  explicit GdbStub(int port);
  ~GdbStub();
  GdbStub(const GdbStub&) = delete;
  GdbStub& operator=(const GdbStub&) = delete;

  int port() const { return port_; }
  bool connected() const { return client_ >= 0; }
  // Blocks until gdb connects (true), or until the flag given to watch_stop_flag() is set (a
  // SIGINT or SIGTERM: false, no client; the run then ends as any interrupted run).  Each
  // connection starts in ack mode.
  bool wait_for_client();
  // A flag a signal handler sets (the command line's SIGINT/SIGTERM): waiting looks at it
  // every 100 ms, since accept() restarts after a handled signal.
  static void watch_stop_flag(const volatile std::sig_atomic_t* flag) { stop_flag_ = flag; }
  // gdb ended the run (k, vKill): the run is then reported as interrupted.
  static bool killed() { return killed_; }
  static constexpr std::size_t kPacketSize = 4096;       // what gdb is told (PacketSize=1000)
  static constexpr std::size_t kMaxPacketBytes = 16384;  // a body we still take
  static constexpr int kAckTimeoutMs = 5000;

  // The hart stopped: says so to gdb (after a resume) and serves its requests until it resumes.
  Resume stopped(GdbTarget& target, const StopReason& why);
  // The former form (breakpoint: a software breakpoint), for callers that know no more.
  Resume stopped(GdbTarget& target, int signal, bool breakpoint = false) {
    StopReason why;
    why.signal = signal;
    why.swbreak = breakpoint;
    return stopped(target, why);
  }
  // While running: true when gdb sent Ctrl-C.  Never blocks.
  bool interrupt_requested();
  // The run is over: tells gdb the inferior exited, then closes the connection.
  void exited(int code);

  static const char* target_xml();

  // The signal gdb resumed with (Csig / Ssig: "pass it on"), 0 for c / s: after an exception
  // stop, non-zero delivers the exception to the firmware's trap handler.
  int resume_signal() const { return resume_signal_; }

 private:
  enum class Fill { data, none, gone };
  Fill fill(int timeout_ms);            // reads what is there into rx_ (-1: wait for it)
  bool read_packet(std::string& out);  // false: the connection is gone
  void send_packet(const std::string& body);
  void send_ack(char c);
  bool take_interrupt();  // removes a Ctrl-C outside any packet from rx_
  std::string handle(GdbTarget& t, const std::string& p, Resume& resume, bool& resumed);
  std::string monitor(GdbTarget& t, const std::string& hex_command);
  void close_client();

  static inline const volatile std::sig_atomic_t* stop_flag_ = nullptr;
  static inline bool killed_ = false;
  int listen_ = -1, client_ = -1, port_ = 0;
  StopReason last_stop_;  // what '?' reports
  int resume_signal_ = 0;
  bool running_ = false;  // gdb is waiting for a stop reply
  bool no_ack_ = false;   // after QStartNoAckMode: no '+'/'-' either way
  // Bytes received and not yet used: rx_[rx_begin_, rx_end_).  The next packet (or a Ctrl-C)
  // may arrive with the one being read, so what follows a packet stays here.
  char rx_[4096];
  std::size_t rx_begin_ = 0, rx_end_ = 0;
};

}  // namespace lensvp::rv32
