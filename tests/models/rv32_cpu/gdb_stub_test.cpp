// The GDB remote-serial-protocol stub against a scripted client on a real socket (what
// gdb-multiarch sends), without a simulation: packets, acks, registers, memory, breakpoints,
// resume, Ctrl-C and the exit report; no-ack mode, packets split over or sharing TCP sends,
// monitor commands, watchpoints and the stop reasons.  The whole exchange is bounded in time.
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
#include <vector>

#include "rv32_cpu/gdb_stub.h"
#include "support/fake_hart.h"

using namespace lensvp::rv32;

namespace {

using lensvp::test::FakeHart;

// $body#xx as it goes on the wire.
std::string framed(const std::string& body) {
  unsigned sum = 0;
  for (char c : body) sum += static_cast<unsigned char>(c);
  char cs[3];
  std::snprintf(cs, sizeof cs, "%02x", sum & 0xFF);
  return "$" + body + "#" + cs;
}

std::string hex(const std::string& text) {
  std::string s;
  char b[3];
  for (unsigned char c : text) {
    std::snprintf(b, sizeof b, "%02x", c);
    s += b;
  }
  return s;
}

std::string unhex(const std::string& h) {
  std::string s;
  for (std::size_t i = 0; i + 1 < h.size(); i += 2) s += static_cast<char>(std::stoi(h.substr(i, 2), nullptr, 16));
  return s;
}

struct Client {
  int fd = -1;
  bool acks = true;  // false: as gdb after QStartNoAckMode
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
  void send(const std::string& body) { send_raw(framed(body)); }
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
    if (acks) send_raw("+");
    return body;
  }
  // Every byte up to the end of the next packet, acks before it included; acknowledges nothing.
  std::string packet_raw() {
    std::string s;
    char c;
    while ((c = byte()) != '#') {
      if (c == '\0') return s + "<timeout>";
      s += c;
    }
    s += '#';
    s += byte();
    s += byte();
    return s;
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

namespace {

// A target with monitor commands; what it was asked is kept for the test to read after the
// exchange.
struct MonitorHart : FakeHart {
  std::vector<std::string> commands;
  std::string monitor(const std::string& command) override {
    commands.push_back(command);
    if (command == "info") return "pc 0x1f4\nmcause 0\n";
    if (command == "long") return std::string(5000, 'z') + "\n";  // more than one packet
    return "";
  }
  std::string monitor_help() override { return "monitor commands: info, long\n"; }
};

// A target with three watchpoints (as a small hart's trigger module): a fourth is refused.
struct WatchHart : FakeHart {
  struct Call {
    WatchKind kind;
    std::uint32_t addr, len;
    bool on;
    bool operator==(const Call& o) const { return kind == o.kind && addr == o.addr && len == o.len && on == o.on; }
  };
  std::vector<Call> calls;
  int active = 0;
  bool set_watchpoint(WatchKind kind, std::uint32_t addr, std::uint32_t len, bool on) override {
    if (on && active == 3) return false;
    calls.push_back({kind, addr, len, on});
    active += on ? 1 : -1;
    return true;
  }
  bool has_watchpoints() const override { return true; }
};

// Serves until gdb kills, detaches or goes; every resume stops again at once.
void serve(GdbStub& stub, GdbTarget& target) {
  stub.wait_for_client();
  for (int k = 0; k < 1000; ++k) {
    const GdbStub::Resume r = stub.stopped(target, GdbStub::StopReason{});
    if (r == GdbStub::Resume::kill || r == GdbStub::Resume::detach) return;
  }
}

struct MonitorReply {
  std::string text, end;  // the O packets' text; the reply after them
  int packets = 0;
  std::size_t longest = 0;  // the longest O packet's body
};

MonitorReply ask_monitor(Client& c, const std::string& command) {
  MonitorReply r;
  c.send("qRcmd," + hex(command));
  for (;;) {
    const std::string p = c.reply();
    if (p == "OK" || p.empty() || p[0] != 'O') {  // "OK" is no O packet: K is no hex digit
      r.end = p;
      return r;
    }
    r.text += unhex(p.substr(1));
    ++r.packets;
    r.longest = std::max(r.longest, p.size());
  }
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// After QStartNoAckMode's OK (acknowledged as usual) the stub sends no '+' or '-' and waits
// for none: a client that never acknowledges gets its whole conversation, the stop reply and
// the exit report at once.  The next connection starts with acks again.
TEST(GdbStub, NoAckModeSendsAndAwaitsNoAcksAndTheNextConnectionStartsWithThem) {
  GdbStub stub(0);
  FakeHart hart;
  GdbStub::Resume first{}, second{}, third{};
  double exit_wait_s = -1;
  std::thread server([&] {
    stub.wait_for_client();
    first = stub.stopped(hart, GdbStub::StopReason{});
    GdbStub::StopReason at_breakpoint;
    at_breakpoint.swbreak = true;
    second = stub.stopped(hart, at_breakpoint);
    const auto t0 = std::chrono::steady_clock::now();
    stub.exited(0);
    exit_wait_s = seconds_since(t0);
    stub.wait_for_client();
    third = stub.stopped(hart, GdbStub::StopReason{});
  });
  {
    Client c(stub.port());
    EXPECT_NE(c.ask("qSupported:multiprocess+;swbreak+").find("QStartNoAckMode+"), std::string::npos);
    EXPECT_EQ(c.ask("QStartNoAckMode"), "OK");
    c.acks = false;
    const auto t0 = std::chrono::steady_clock::now();
    c.send("?");
    EXPECT_EQ(c.packet_raw(), framed("S05")) << "no '+' before the reply";
    c.send("m1000,4");
    EXPECT_EQ(c.packet_raw(), framed("00010203"));
    c.send_raw("$m1000,4#00");  // a bad checksum: dropped, no '-'
    c.send("p20");
    EXPECT_EQ(c.packet_raw(), framed("f4010000")) << "nothing was sent for the bad packet";
    c.send("c");
    EXPECT_EQ(c.packet_raw(), framed("T05swbreak:;")) << "no '+' for the c, the stop reply at once";
    c.send("c");
    EXPECT_EQ(c.packet_raw(), framed("W00")) << "no '+' for the c, the exit report at once";
    EXPECT_EQ(c.byte(), '\0') << "closed after the exit report";
    EXPECT_LT(seconds_since(t0), GdbStub::kAckTimeoutMs / 1000.0 / 2) << "the stub waited for acks";
  }
  {
    Client c(stub.port());
    c.send("?");
    EXPECT_EQ(c.byte(), '+') << "a new connection is in ack mode";
    EXPECT_EQ(c.reply(), "S05");
    c.send("k");
    EXPECT_EQ(c.byte(), '+');
  }
  server.join();
  EXPECT_EQ(first, GdbStub::Resume::run);
  EXPECT_EQ(second, GdbStub::Resume::run);
  EXPECT_EQ(third, GdbStub::Resume::kill);
  EXPECT_GE(exit_wait_s, 0.0);
  EXPECT_LT(exit_wait_s, 1.0) << "the exit report waited for an ack";
}

// The stub reads what the socket has, not a byte at a time: a packet that comes in pieces is
// put together, and packets that come together are each answered, in order (also more of them
// than its buffer holds at once).
TEST(GdbStub, PacketsSplitAcrossSendsOrSharingOneAreEachServed) {
  GdbStub stub(0);
  FakeHart hart;
  std::thread server([&] { serve(stub, hart); });
  {
    Client c(stub.port());
    const std::string m = framed("m1000,4");
    c.send_raw(m.substr(0, 3));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    c.send_raw(m.substr(3, 5));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    c.send_raw(m.substr(8));
    EXPECT_EQ(c.reply(), "00010203");
    c.send_raw(framed("m1000,4") + framed("p20") + framed("m1002,2"));
    EXPECT_EQ(c.reply(), "00010203");
    EXPECT_EQ(c.reply(), "f4010000");
    EXPECT_EQ(c.reply(), "0203");
    std::string many;
    for (int k = 0; k < 700; ++k) many += framed(k % 2 ? "p20" : "p5");  // about 4.9 KB
    c.send_raw(many);
    int in_order = 0;
    for (int k = 0; k < 700; ++k) in_order += c.reply() == (k % 2 ? "f4010000" : "05050505");
    EXPECT_EQ(in_order, 700);
    c.send("k");
    EXPECT_EQ(c.byte(), '+');
  }
  server.join();
}

// Ctrl-C may come in one send with other bytes: after a c, before the next packet, after a
// packet sent early.  Each is seen, and the packets beside it are still served.
TEST(GdbStub, ACtrlCAmongOtherBytesIsSeenAndThePacketsBesideItKept) {
  GdbStub stub(0);
  FakeHart hart;
  int interrupts = 0;
  GdbStub::Resume last{};
  std::thread server([&] {
    stub.wait_for_client();
    last = stub.stopped(hart, GdbStub::StopReason{});
    while (last == GdbStub::Resume::run) {
      bool interrupted = false;
      for (int k = 0; k < 10000 && !interrupted; ++k) {
        interrupted = stub.interrupt_requested();
        if (!interrupted) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      interrupts += interrupted;
      last = stub.stopped(hart, GdbStub::kSigint);
    }
  });
  {
    Client c(stub.port());
    c.send_raw(framed("c") + "\x03");
    EXPECT_EQ(c.byte(), '+');
    EXPECT_EQ(c.reply(), "S02") << "the Ctrl-C behind the c";
    c.send("c");
    EXPECT_EQ(c.byte(), '+');
    c.send_raw("\x03" + framed("m1000,4"));
    EXPECT_EQ(c.reply(), "S02") << "the Ctrl-C before a packet";
    EXPECT_EQ(c.reply(), "00010203") << "and the packet after it";
    c.send("c");
    EXPECT_EQ(c.byte(), '+');
    c.send_raw("+" + framed("p20") + "\x03");
    EXPECT_EQ(c.reply(), "S02") << "the Ctrl-C behind a packet sent early";
    EXPECT_EQ(c.reply(), "f4010000") << "and that packet";
    c.send("k");
    EXPECT_EQ(c.byte(), '+');
  }
  server.join();
  EXPECT_EQ(interrupts, 3);
  EXPECT_EQ(last, GdbStub::Resume::kill);
}

// "monitor info": the target's text comes back as console output (O packets, split to fit
// the packet size), then OK; a command the target does not know shows its help.
TEST(GdbStub, MonitorCommandsPrintTheTargetsTextOrItsHelp) {
  GdbStub stub(0);
  MonitorHart hart;
  std::thread server([&] { serve(stub, hart); });
  {
    Client c(stub.port());
    MonitorReply r = ask_monitor(c, "info");
    EXPECT_EQ(r.text, "pc 0x1f4\nmcause 0\n");
    EXPECT_EQ(r.end, "OK");
    r = ask_monitor(c, "long");
    EXPECT_EQ(r.text, std::string(5000, 'z') + "\n");
    EXPECT_EQ(r.end, "OK");
    EXPECT_GE(r.packets, 2);
    EXPECT_LE(r.longest, GdbStub::kPacketSize);
    r = ask_monitor(c, "frob");
    EXPECT_EQ(r.text, "monitor commands: info, long\n");
    EXPECT_EQ(r.end, "OK");
    EXPECT_EQ(c.ask("qRcmd,7a7"), "E01") << "an odd number of hex digits";
    EXPECT_EQ(c.ask("qRcmd,zz"), "E01");
    c.send("k");
    EXPECT_EQ(c.byte(), '+');
  }
  server.join();
  EXPECT_EQ(hart.commands, (std::vector<std::string>{"info", "long", "frob"}));
}

// Z2/Z3/Z4 (write, read, access watchpoints: addr,length) reach the target with their kind;
// z removes; the target's refusal (a fourth) is an error; breakpoints are as they were.
TEST(GdbStub, WatchpointsReachTheTargetAndItsRefusalIsAnError) {
  GdbStub stub(0);
  WatchHart hart;
  std::thread server([&] { serve(stub, hart); });
  {
    Client c(stub.port());
    EXPECT_EQ(c.ask("Z2,1000,4"), "OK");
    EXPECT_EQ(c.ask("Z3,1004,2"), "OK");
    EXPECT_EQ(c.ask("Z4,1008,1"), "OK");
    EXPECT_EQ(c.ask("Z2,2000,4"), "E01") << "the target has three";
    EXPECT_EQ(c.ask("z2,1000,4"), "OK");
    EXPECT_EQ(c.ask("z3,1004,2"), "OK");
    EXPECT_EQ(c.ask("z4,1008,1"), "OK");
    EXPECT_EQ(c.ask("Z2,1000"), "E01") << "no length";
    EXPECT_EQ(c.ask("Z0,1f8,2"), "OK");
    EXPECT_EQ(c.ask("Z5,1000,4"), "") << "no such type";
    c.send("k");
    EXPECT_EQ(c.byte(), '+');
  }
  server.join();
  using W = WatchKind;
  const std::vector<WatchHart::Call> expected = {{W::write, 0x1000, 4, true},  {W::read, 0x1004, 2, true},
                                                 {W::access, 0x1008, 1, true}, {W::write, 0x1000, 4, false},
                                                 {W::read, 0x1004, 2, false},  {W::access, 0x1008, 1, false}};
  EXPECT_TRUE(hart.calls == expected) << hart.calls.size() << " calls";
  EXPECT_EQ(hart.bps.count(0x1f8), 1u);
}

// A target that has neither (GdbTarget's defaults): gdb is told the packets are unsupported.
TEST(GdbStub, WithoutMonitorOrWatchpointsTheirPacketsAreUnsupported) {
  GdbStub stub(0);
  FakeHart hart;
  std::thread server([&] { serve(stub, hart); });
  {
    Client c(stub.port());
    EXPECT_EQ(c.ask("qRcmd," + hex("info")), "");
    for (const char* z : {"Z2,1000,4", "Z3,1000,4", "Z4,1000,4", "z2,1000,4"}) EXPECT_EQ(c.ask(z), "") << z;
    c.send("k");
    EXPECT_EQ(c.byte(), '+');
  }
  server.join();
}

// Each stop says why: a watchpoint with its kind and data address, a breakpoint as swbreak, an
// exception with its signal (SIGSEGV access fault, SIGILL, SIGBUS misaligned); '?' repeats it.
// After a stop with a signal gdb resumes with C/S and the signal: served as c/s.
TEST(GdbStub, StopsAreReportedWithTheirReasonAndQuestionMarkRepeatsIt) {
  EXPECT_EQ(GdbStub::kSigill, 4);
  EXPECT_EQ(GdbStub::kSigbus, 10) << "GDB's number (7 is SIGEMT there)";
  EXPECT_EQ(GdbStub::kSigsegv, 11);
  GdbStub stub(0);
  FakeHart hart;
  const auto watch = [](WatchKind kind, std::uint32_t addr) {
    GdbStub::StopReason r;
    r.watch = kind;
    r.watch_addr = addr;
    return r;
  };
  const auto sig = [](int signal) {
    GdbStub::StopReason r;
    r.signal = signal;
    return r;
  };
  struct Stop {
    std::string resume;  // what gdb sent
    GdbStub::StopReason why;
    std::string reply;
  };
  const std::vector<Stop> stops = {{"c", watch(WatchKind::write, 0x1004), "T05watch:1004;"},
                                   {"c", watch(WatchKind::read, 0x1008), "T05rwatch:1008;"},
                                   {"s", watch(WatchKind::access, 0x100c), "T05awatch:100c;"},
                                   {"c", sig(GdbStub::kSigsegv), "S0b"},
                                   {"C0b", sig(GdbStub::kSigill), "S04"},
                                   {"S04;200", sig(GdbStub::kSigbus), "S0a"}};
  std::vector<GdbStub::Resume> resumes;
  std::thread server([&] {
    stub.wait_for_client();
    resumes.push_back(stub.stopped(hart, GdbStub::StopReason{}));
    for (const Stop& s : stops) resumes.push_back(stub.stopped(hart, s.why));
    resumes.push_back(stub.stopped(hart, GdbStub::kSigtrap, true));  // the former form
  });
  {
    Client c(stub.port());
    EXPECT_EQ(c.ask("?"), "S05");
    for (const Stop& s : stops) {
      c.send(s.resume);
      EXPECT_EQ(c.byte(), '+');
      EXPECT_EQ(c.reply(), s.reply) << "after " << s.resume;
      EXPECT_EQ(c.ask("?"), s.reply) << "'?' repeats the last stop";
    }
    EXPECT_EQ(c.ask("p20"), "00020000") << "S04;200 resumed at 0x200";
    c.send("C0a");
    EXPECT_EQ(c.byte(), '+');
    EXPECT_EQ(c.reply(), "T05swbreak:;");
    EXPECT_EQ(c.ask("?"), "T05swbreak:;");
    c.send("k");
    EXPECT_EQ(c.byte(), '+');
  }
  server.join();
  using R = GdbStub::Resume;
  EXPECT_EQ(resumes, (std::vector<R>{R::run, R::run, R::step, R::run, R::run, R::step, R::run, R::kill}));
}
