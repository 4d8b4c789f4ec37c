// A GDB remote-serial-protocol stub for one rv32 hart (plain C++, POSIX sockets).  It listens
// on 127.0.0.1 only.  Served: ? g G p P m M c s Z0/z0 (Z1/z1 alike) k D, qSupported,
// qXfer:features:read (the rv32 target description: x0..x31, pc and the machine CSRs),
// Ctrl-C while running; anything else answers the empty packet (unsupported).
#pragma once

#include <csignal>

#include <cstddef>
#include <cstdint>
#include <string>

namespace lensvp::rv32 {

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
};

class GdbStub {
 public:
  enum class Resume { run, step, detach, kill };
  enum Signal { kSigint = 2, kSigtrap = 5 };

  // Binds 127.0.0.1:port (0: a free port the system picks); std::invalid_argument when it cannot.
  explicit GdbStub(int port);
  ~GdbStub();
  GdbStub(const GdbStub&) = delete;
  GdbStub& operator=(const GdbStub&) = delete;

  int port() const { return port_; }
  bool connected() const { return client_ >= 0; }
  // Blocks until gdb connects (true), or until the flag given to watch_stop_flag() is set (a
  // SIGINT or SIGTERM: false, no client; the run then ends as any interrupted run).
  bool wait_for_client();
  // A flag a signal handler sets (the command line's SIGINT/SIGTERM): waiting looks at it
  // every 100 ms, since accept() restarts after a handled signal.
  static void watch_stop_flag(const volatile std::sig_atomic_t* flag) { stop_flag_ = flag; }
  // gdb ended the run (k, vKill): the run is then reported as interrupted.
  static bool killed() { return killed_; }
  static constexpr std::size_t kMaxPacketBytes = 16384;  // a body; PacketSize=1000 (4096) is what gdb is told
  static constexpr int kAckTimeoutMs = 5000;

  // The hart stopped: says so to gdb (after a resume) and serves its requests until it resumes.
  // breakpoint: stopped at a software breakpoint (reported as swbreak).
  Resume stopped(GdbTarget& target, int signal, bool breakpoint = false);
  // While running: true when gdb sent Ctrl-C.  Never blocks.
  bool interrupt_requested();
  // The run is over: tells gdb the inferior exited, then closes the connection.
  void exited(int code);

  static const char* target_xml();

 private:
  bool read_packet(std::string& out);  // false: the connection is gone
  void send_packet(const std::string& body);
  std::string handle(GdbTarget& t, const std::string& p, Resume& resume, bool& resumed);
  void close_client();

  static inline const volatile std::sig_atomic_t* stop_flag_ = nullptr;
  static inline bool killed_ = false;
  int listen_ = -1, client_ = -1, port_ = 0;
  int last_signal_ = kSigtrap;
  bool running_ = false;  // gdb is waiting for a stop reply
};

}  // namespace lensvp::rv32
