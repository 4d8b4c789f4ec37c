// libFuzzer: the GDB remote-serial-protocol stub (rv32::GdbStub) on a real loopback socket:
// the input is what a client sends (packets, acks, Ctrl-C, garbage), the stub serves it to a
// small fake hart until the input ends.  Every reply must be sent and nothing may crash, hang
// or grow without bound.  Seeded with recorded gdb-multiarch exchanges.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <map>

#include "rv32_cpu/gdb_stub.h"

namespace {

struct FakeHart : lensvp::rv32::GdbTarget {
  std::uint32_t x[33] = {};
  std::map<std::uint32_t, std::uint8_t> mem;
  bool read_register(unsigned n, std::uint32_t& v) override {
    if (n > 32) return false;
    v = x[n];
    return true;
  }
  bool write_register(unsigned n, std::uint32_t v) override {
    if (n > 32) return false;
    x[n] = v;
    return true;
  }
  // 64 KiB of memory at 0: enough for every read and write a packet can name.
  std::size_t read_memory(std::uint32_t addr, std::uint8_t* out, std::size_t len) override {
    std::size_t n = 0;
    for (; n < len && addr + n < 0x10000 && addr + n >= addr; ++n) out[n] = mem.count(addr + n) ? mem[addr + n] : 0;
    return n;
  }
  std::size_t write_memory(std::uint32_t addr, const std::uint8_t* in, std::size_t len) override {
    std::size_t n = 0;
    for (; n < len && addr + n < 0x10000 && addr + n >= addr; ++n) mem[addr + n] = in[n];
    return n;
  }
  void set_breakpoint(std::uint32_t, bool) override {}
};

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
  FakeHart hart;
  using Resume = lensvp::rv32::GdbStub::Resume;
  // Serve until gdb detaches, kills or goes (a continue or a step: stopped again at once).
  for (int stops = 0; stub.connected() && stops < 100000; ++stops) {
    const Resume r = stub.stopped(hart, lensvp::rv32::GdbStub::kSigtrap);
    if (r == Resume::detach || r == Resume::kill) break;
  }
  ::close(fd);
  return 0;
}
