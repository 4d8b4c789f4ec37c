// libFuzzer: the GDB remote-serial-protocol stub (rv32::GdbStub) on a real loopback socket:
// the input is what a client sends (packets, acks, Ctrl-C, garbage), the stub serves it to a
// small fake hart (tests/support/fake_hart.h, with a monitor command and watchpoints) until the
// input ends, stopping for each reason in turn.  Every reply must be sent and nothing may crash,
// hang or grow without bound.  Seeded with recorded gdb-multiarch exchanges.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <string>

#include "rv32_cpu/gdb_stub.h"
#include "support/fake_hart.h"

namespace {

using lensvp::rv32::GdbStub;
using lensvp::rv32::WatchKind;

struct FuzzHart : lensvp::test::FakeHart {
  int watchpoints = 0;
  std::string monitor(const std::string& command) override {
    return command.rfind("echo ", 0) == 0 ? command.substr(5) + "\n" : "";  // any length: split into O packets
  }
  std::string monitor_help() override { return "monitor commands: echo TEXT\n"; }
  bool set_watchpoint(WatchKind, std::uint32_t, std::uint32_t, bool on) override {
    if (on && watchpoints == 4) return false;
    if (on) ++watchpoints;
    else if (watchpoints > 0) --watchpoints;
    return true;
  }
  bool has_watchpoints() const override { return true; }
};

GdbStub::StopReason reason(int k) {
  GdbStub::StopReason r;
  switch (k % 5) {
    case 1: r.swbreak = true; break;
    case 2: r.watch = WatchKind(2 + k % 3), r.watch_addr = 0x1000u + unsigned(k); break;
    case 3: r.signal = GdbStub::kSigsegv; break;
    case 4: r.signal = GdbStub::kSigint; break;
  }
  return r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static lensvp::rv32::GdbStub stub(0);  // one listening socket for every input
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(stub.port()));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (fd < 0 || ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) std::abort();
  // The whole input, then end-of-stream: the stub reads it all and sees the client go.
  for (std::size_t done = 0; done < size;) {
    const ssize_t n = ::send(fd, data + done, size - done, MSG_NOSIGNAL);
    if (n <= 0) std::abort();
    done += std::size_t(n);
  }
  ::shutdown(fd, SHUT_WR);
  if (!stub.wait_for_client()) std::abort();
  FuzzHart hart;
  using Resume = GdbStub::Resume;
  // Serve until gdb detaches, kills or goes (a continue or a step: stopped again at once,
  // after one look for a Ctrl-C among what follows).
  for (int stops = 0; stub.connected() && stops < 100000; ++stops) {
    const Resume r = stub.stopped(hart, reason(stops));
    if (r == Resume::detach || r == Resume::kill) break;
    if (r == Resume::run) stub.interrupt_requested();
  }
  ::close(fd);
  return 0;
}
