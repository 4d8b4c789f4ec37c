// The GDB remote-serial-protocol stub against a scripted client on a real socket (what
// gdb-multiarch sends), without a simulation: packets, acks, registers, memory, breakpoints,
// resume, Ctrl-C and the exit report.  The whole exchange is bounded in time.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <thread>

#include "rv32_cpu/gdb_stub.h"
#include "support/fake_hart.h"

using namespace lensvp::rv32;

namespace {

using lensvp::test::FakeHart;

struct Client {
  int fd = -1;
  explicit Client(int port) {
    fd = ::socket(AF_INET, SOCK_STREAM, 0);
    timeval tv{10, 0};  // no read may hang the test
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  }
  ~Client() { ::close(fd); }
  void send_raw(const std::string& s) { ASSERT_EQ(::send(fd, s.data(), s.size(), 0), static_cast<ssize_t>(s.size())); }
  void send(const std::string& body) {
    unsigned sum = 0;
    for (char c : body) sum += static_cast<unsigned char>(c);
    char cs[3];
    std::snprintf(cs, sizeof cs, "%02x", sum & 0xFF);
    send_raw("$" + body + "#" + cs);
  }
  char byte() {
    char c = 0;
    return ::recv(fd, &c, 1, 0) == 1 ? c : '\0';
  }
  // The next packet's body (acks before it are skipped); acknowledges it.
  std::string reply() {
    char c;
    while ((c = byte()) != '$')
      if (c == '\0') return "<timeout>";
    std::string body;
    while ((c = byte()) != '#') {
      if (c == '\0') return "<timeout>";
      body += c;
    }
    byte();
    byte();
    send_raw("+");
    return body;
  }
  std::string ask(const std::string& body) {
    send(body);
    return reply();
  }
};

}  // namespace

TEST(GdbStub, ServesRegistersMemoryBreakpointsResumeAndCtrlC) {
  GdbStub stub(0);
  ASSERT_GT(stub.port(), 0);
  FakeHart hart;
  GdbStub::Resume first{}, second{};
  bool interrupted = false;
  std::thread server([&] {
    stub.wait_for_client();
    first = stub.stopped(hart, GdbStub::kSigtrap);
    // "Running": poll for Ctrl-C, as the CPU does at each quantum (bounded: 10 s).
    for (int k = 0; k < 10000 && !interrupted; ++k) {
      interrupted = stub.interrupt_requested();
      if (!interrupted) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    second = stub.stopped(hart, GdbStub::kSigint);
    stub.exited(0);
  });
  {
    Client c(stub.port());
    const std::string sup = c.ask("qSupported:multiprocess+;swbreak+;xmlRegisters=i386");
    EXPECT_NE(sup.find("qXfer:features:read+"), std::string::npos) << sup;
    const std::string xml = c.ask("qXfer:features:read:target.xml:0,fff");
    EXPECT_EQ(xml.substr(0, 6), "l<?xml") << xml.substr(0, 40);
    EXPECT_NE(xml.find("<architecture>riscv:rv32</architecture>"), std::string::npos);
    EXPECT_NE(xml.find("org.gnu.gdb.riscv.cpu"), std::string::npos);
    EXPECT_EQ(c.ask("?"), "S05");
    const std::string g = c.ask("g");
    ASSERT_EQ(g.size(), 33u * 8);
    EXPECT_EQ(g.substr(0, 8), "00000000");
    EXPECT_EQ(g.substr(8, 8), "01010101");
    EXPECT_EQ(g.substr(32 * 8), "f4010000") << "pc, little-endian";
    EXPECT_EQ(c.ask("p20"), "f4010000");
    EXPECT_EQ(c.ask("P5=78563412"), "OK");
    EXPECT_EQ(hart.x[5], 0x12345678u);
    EXPECT_EQ(c.ask("m1000,4"), "00010203");
    EXPECT_EQ(c.ask("M1002,2:abcd"), "OK");
    EXPECT_EQ(c.ask("m1000,4"), "0001abcd");
    EXPECT_EQ(c.ask("m9000,4"), "E14") << "nothing there";
    EXPECT_EQ(c.ask("Z0,1f8,2"), "OK");
    EXPECT_EQ(hart.bps.count(0x1f8), 1u);
    EXPECT_EQ(c.ask("z0,1f8,2"), "OK");
    EXPECT_EQ(hart.bps.count(0x1f8), 0u);
    EXPECT_EQ(c.ask("Z2,1000,4"), "") << "watchpoints: unsupported";
    EXPECT_EQ(c.ask("vMustReplyEmpty"), "");
    c.send("c");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    c.send_raw(std::string(1, '\x03'));
    EXPECT_EQ(c.reply(), "S02") << "Ctrl-C stops with SIGINT";
    c.send("k");
    EXPECT_EQ(c.byte(), '+');
  }
  server.join();
  EXPECT_EQ(first, GdbStub::Resume::run);
  EXPECT_TRUE(interrupted);
  EXPECT_EQ(second, GdbStub::Resume::kill);
}

TEST(GdbStub, ABusyPortIsRefusedWithAClearMessage) {
  GdbStub a(0);
  try {
    GdbStub b(a.port());
    FAIL() << "bound a port in use";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cannot listen on 127.0.0.1:" + std::to_string(a.port())), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(GdbStub(70000), std::invalid_argument);
}

// Issue #28: a packet whose checksum is wrong is refused ('-') and not acted on; a body longer
// than the stub takes is refused without growing; the exit report does not wait for ever for a
// client that never acknowledges it.
TEST(GdbStub, BadChecksumsAndOversizedPacketsAreRefusedAndASilentClientIsNotWaitedFor) {
  GdbStub stub(0);
  FakeHart hart;
  GdbStub::Resume resume{};
  double exit_wait_s = -1;
  std::thread server([&] {
    stub.wait_for_client();
    resume = stub.stopped(hart, GdbStub::kSigtrap);
    const auto t0 = std::chrono::steady_clock::now();
    stub.exited(0);
    exit_wait_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });
  {
    Client c(stub.port());
    c.send_raw("$M1000,4:deadbeef#00");  // the sum is 0x1b, not 0x00
    EXPECT_EQ(c.byte(), '-');
    EXPECT_EQ(c.ask("m1000,4"), "00010203") << "the write with a bad checksum was not done";
    c.send(std::string(GdbStub::kMaxPacketBytes + 100, 'x'));
    EXPECT_EQ(c.byte(), '-') << "an oversized packet is refused";
    EXPECT_EQ(c.ask("?"), "S05") << "and the stub still serves";
    c.send("c");
    EXPECT_EQ(c.byte(), '+');
    // Now silent: the W00 that follows is never acknowledged.
    char w[8] = {};
    EXPECT_EQ(::recv(c.fd, w, 4, MSG_WAITALL), 4);
    EXPECT_EQ(std::string(w, 4), "$W00");
    server.join();
  }
  EXPECT_EQ(resume, GdbStub::Resume::run);
  EXPECT_GE(exit_wait_s, 0.0);
  EXPECT_LT(exit_wait_s, GdbStub::kAckTimeoutMs / 1000.0 + 2.0) << "the exit waited for the silent client";
}
