// libFuzzer: the GDB remote-serial-protocol stub (rv32::GdbStub) on a real loopback socket:
// the input is what a client sends (packets, acks, Ctrl-C, garbage), the stub serves it to a
// small fake hart (tests/support/fake_hart.h) until the input ends.  Every reply must be sent and nothing may crash, hang
// or grow without bound.  Seeded with recorded gdb-multiarch exchanges.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>

#include "rv32_cpu/gdb_stub.h"
#include "support/fake_hart.h"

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
  lensvp::test::FakeHart hart;
  using Resume = lensvp::rv32::GdbStub::Resume;
  // Serve until gdb detaches, kills or goes (a continue or a step: stopped again at once).
  for (int stops = 0; stub.connected() && stops < 100000; ++stops) {
    const Resume r = stub.stopped(hart, lensvp::rv32::GdbStub::kSigtrap);
    if (r == Resume::detach || r == Resume::kill) break;
  }
  ::close(fd);
  return 0;
}
