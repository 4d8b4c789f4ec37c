#include "rv32_cpu/gdb_stub.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace lensvp::rv32 {

namespace {

const char kTargetXml[] =
    "<?xml version=\"1.0\"?>\n<!DOCTYPE target SYSTEM \"gdb-target.dtd\">\n<target version=\"1.0\">\n"
    "<architecture>riscv:rv32</architecture>\n<feature name=\"org.gnu.gdb.riscv.cpu\">\n"
    "<reg name=\"zero\" bitsize=\"32\" type=\"int\" regnum=\"0\"/><reg name=\"ra\" bitsize=\"32\" type=\"code_ptr\"/>"
    "<reg name=\"sp\" bitsize=\"32\" type=\"data_ptr\"/><reg name=\"gp\" bitsize=\"32\" type=\"data_ptr\"/>"
    "<reg name=\"tp\" bitsize=\"32\" type=\"data_ptr\"/><reg name=\"t0\" bitsize=\"32\" type=\"int\"/>"
    "<reg name=\"t1\" bitsize=\"32\" type=\"int\"/><reg name=\"t2\" bitsize=\"32\" type=\"int\"/>"
    "<reg name=\"fp\" bitsize=\"32\" type=\"data_ptr\"/><reg name=\"s1\" bitsize=\"32\" type=\"int\"/>"
    "<reg name=\"a0\" bitsize=\"32\" type=\"int\"/><reg name=\"a1\" bitsize=\"32\" type=\"int\"/>"
    "<reg name=\"a2\" bitsize=\"32\" type=\"int\"/><reg name=\"a3\" bitsize=\"32\" type=\"int\"/>"
    "<reg name=\"a4\" bitsize=\"32\" type=\"int\"/><reg name=\"a5\" bitsize=\"32\" type=\"int\"/>"
    "<reg name=\"a6\" bitsize=\"32\" type=\"int\"/><reg name=\"a7\" bitsize=\"32\" type=\"int\"/>"
    "<reg name=\"s2\" bitsize=\"32\" type=\"int\"/><reg name=\"s3\" bitsize=\"32\" type=\"int\"/>"
    "<reg name=\"s4\" bitsize=\"32\" type=\"int\"/><reg name=\"s5\" bitsize=\"32\" type=\"int\"/>"
    "<reg name=\"s6\" bitsize=\"32\" type=\"int\"/><reg name=\"s7\" bitsize=\"32\" type=\"int\"/>"
    "<reg name=\"s8\" bitsize=\"32\" type=\"int\"/><reg name=\"s9\" bitsize=\"32\" type=\"int\"/>"
    "<reg name=\"s10\" bitsize=\"32\" type=\"int\"/><reg name=\"s11\" bitsize=\"32\" type=\"int\"/>"
    "<reg name=\"t3\" bitsize=\"32\" type=\"int\"/><reg name=\"t4\" bitsize=\"32\" type=\"int\"/>"
    "<reg name=\"t5\" bitsize=\"32\" type=\"int\"/><reg name=\"t6\" bitsize=\"32\" type=\"int\"/>"
    "<reg name=\"pc\" bitsize=\"32\" type=\"code_ptr\"/>\n</feature>\n"
    "<feature name=\"org.gnu.gdb.riscv.csr\">\n"
    "<reg name=\"mstatus\" bitsize=\"32\" regnum=\"833\"/><reg name=\"misa\" bitsize=\"32\" regnum=\"834\"/>"
    "<reg name=\"mie\" bitsize=\"32\" regnum=\"837\"/><reg name=\"mtvec\" bitsize=\"32\" regnum=\"838\"/>"
    "<reg name=\"mscratch\" bitsize=\"32\" regnum=\"897\"/><reg name=\"mepc\" bitsize=\"32\" regnum=\"898\"/>"
    "<reg name=\"mcause\" bitsize=\"32\" regnum=\"899\"/><reg name=\"mtval\" bitsize=\"32\" regnum=\"900\"/>"
    "<reg name=\"mip\" bitsize=\"32\" regnum=\"901\"/><reg name=\"mcycle\" bitsize=\"32\" regnum=\"2881\"/>"
    "<reg name=\"minstret\" bitsize=\"32\" regnum=\"2883\"/><reg name=\"mhartid\" bitsize=\"32\" regnum=\"3925\"/>\n"
    "</feature>\n</target>\n";

const char kHex[] = "0123456789abcdef";

std::string hex_bytes(const std::uint8_t* p, std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    s += kHex[p[i] >> 4];
    s += kHex[p[i] & 15];
  }
  return s;
}

std::string hex_text(const std::string& s) {
  return hex_bytes(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
}

std::string hex_le32(std::uint32_t v) {
  std::uint8_t b[4] = {std::uint8_t(v), std::uint8_t(v >> 8), std::uint8_t(v >> 16), std::uint8_t(v >> 24)};
  return hex_bytes(b, 4);
}

int nibble(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool parse_hex_bytes(const std::string& s, std::size_t pos, std::size_t n, std::vector<std::uint8_t>& out) {
  if (s.size() < pos + 2 * n) return false;
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int hi = nibble(s[pos + 2 * i]), lo = nibble(s[pos + 2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    out[i] = static_cast<std::uint8_t>(hi << 4 | lo);
  }
  return true;
}

std::uint32_t le32(const std::uint8_t* b) {
  return std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 | std::uint32_t(b[3]) << 24;
}

// "addr,len" (hex) at pos; pos moves past it.
bool parse_addr_len(const std::string& s, std::size_t& pos, std::uint32_t& addr, std::uint32_t& len) {
  char* end = nullptr;
  addr = static_cast<std::uint32_t>(std::strtoul(s.c_str() + pos, &end, 16));
  if (*end != ',') return false;
  len = static_cast<std::uint32_t>(std::strtoul(end + 1, &end, 16));
  pos = static_cast<std::size_t>(end - s.c_str());
  return true;
}

// A stop with nothing more to say is S<signal>: gdb takes it as a T without fields, and it is
// what the stub sent before stops had reasons (the first tests still check it).
std::string stop_reply(const GdbStub::StopReason& why) {
  char buf[48];
  if (why.watch) {
    const char* name = *why.watch == WatchKind::read ? "rwatch" : *why.watch == WatchKind::access ? "awatch" : "watch";
    std::snprintf(buf, sizeof buf, "T%02x%s:%x;", why.signal & 0xFF, name, unsigned(why.watch_addr));
  } else {
    std::snprintf(buf, sizeof buf, why.swbreak ? "T%02xswbreak:;" : "S%02x", why.signal & 0xFF);
  }
  return buf;
}

int ms_until(std::chrono::steady_clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
  return static_cast<int>(std::max<std::chrono::milliseconds::rep>(left.count(), 0));
}

}  // namespace

const char* GdbStub::target_xml() { return kTargetXml; }

GdbStub::GdbStub(int port) {
  if (port < 0 || port > 65535)
    throw std::invalid_argument("--gdb " + std::to_string(port) + ": not a TCP port (0..65535; 0: any free port)");
  listen_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_ < 0) throw std::invalid_argument(std::string("--gdb: cannot open a socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(listen_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // never other addresses
  if (::bind(listen_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(listen_, 1) != 0) {
    const std::string why = std::strerror(errno);
    ::close(listen_);
    listen_ = -1;
    throw std::invalid_argument("--gdb " + std::to_string(port) + ": cannot listen on 127.0.0.1:" + std::to_string(port) +
                                " (" + why + "); choose a free port, or 0 for any");
  }
  socklen_t len = sizeof a;
  ::getsockname(listen_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
}

GdbStub::~GdbStub() {
  close_client();
  if (listen_ >= 0) ::close(listen_);
}

void GdbStub::close_client() {
  if (client_ >= 0) ::close(client_);
  client_ = -1;
  rx_begin_ = rx_end_ = 0;  // nothing of this connection reaches the next
  no_ack_ = false;
}

bool GdbStub::wait_for_client() {
  std::fprintf(stderr, "lensvp: waiting for gdb on 127.0.0.1:%d (target remote :%d)\n", port_, port_);
  std::fflush(stderr);
  for (;;) {
    if (stop_flag_ && *stop_flag_) return false;
    pollfd p{listen_, POLLIN, 0};
    const int ready = ::poll(&p, 1, 100);
    if (ready < 0 && errno != EINTR) throw std::runtime_error(std::string("gdb stub: poll failed: ") + std::strerror(errno));
    if (ready <= 0) continue;
    client_ = ::accept4(listen_, nullptr, nullptr, SOCK_CLOEXEC);
    if (client_ >= 0) break;
    if (errno != EINTR && errno != EAGAIN && errno != ECONNABORTED)
      throw std::runtime_error(std::string("gdb stub: accept failed: ") + std::strerror(errno));
  }
  const int one = 1;
  ::setsockopt(client_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  running_ = false;
  no_ack_ = false;
  rx_begin_ = rx_end_ = 0;
  return true;
}

GdbStub::Fill GdbStub::fill(int timeout_ms) {
  if (client_ < 0) return Fill::gone;
  if (rx_begin_ > 0) {
    std::memmove(rx_, rx_ + rx_begin_, rx_end_ - rx_begin_);
    rx_end_ -= rx_begin_;
    rx_begin_ = 0;
  }
  if (rx_end_ == sizeof rx_) return Fill::none;  // full: what is there is used first
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(std::max(timeout_ms, 0));
  for (;;) {
    if (timeout_ms >= 0) {
      pollfd p{client_, POLLIN, 0};
      const int ready = ::poll(&p, 1, ms_until(deadline));
      if (ready < 0 && errno == EINTR) continue;
      if (ready < 0) return Fill::gone;
      if (ready == 0) return Fill::none;
    }
    const ssize_t n = ::recv(client_, rx_ + rx_end_, sizeof rx_ - rx_end_, 0);
    if (n > 0) {
      rx_end_ += static_cast<std::size_t>(n);
      return Fill::data;
    }
    if (n < 0 && errno == EINTR) continue;
    return Fill::gone;  // 0: gdb closed the connection; an error: taken as gone
  }
}

void GdbStub::send_ack(char c) {
  if (!no_ack_ && client_ >= 0) ::send(client_, &c, 1, MSG_NOSIGNAL);
}

bool GdbStub::read_packet(std::string& out) {
  // $body#xx: a body longer than we said we take (PacketSize) or a checksum that does not
  // match is refused with '-' and not acted on (gdb sends it again); nothing grows unbounded.
  // In no-ack mode such a packet is dropped without a word: over TCP it is a client's bug, and
  // acting on it (a corrupted M) would be worse than gdb's timeout.
  enum { kIdle, kBody, kSum1, kSum2 } st = kIdle;
  out.clear();
  char sum_hi = 0;
  unsigned sum = 0;
  bool too_long = false;
  for (;;) {
    if (rx_begin_ == rx_end_ && fill(-1) != Fill::data) return false;
    const char c = rx_[rx_begin_++];
    switch (st) {
      case kIdle:
        if (c == '$') st = kBody, sum = 0, too_long = false, out.clear();  // '+', '-', a stray Ctrl-C: ignored
        break;
      case kBody:
        if (c == '#') {
          st = kSum1;
        } else if (c == '$') {  // a new packet before this one ended: start again
          sum = 0, too_long = false, out.clear();
        } else {
          sum += static_cast<unsigned char>(c);
          if (out.size() < kMaxPacketBytes) out += c;
          else too_long = true;
        }
        break;
      case kSum1:
        sum_hi = c;
        st = kSum2;
        break;
      case kSum2: {
        st = kIdle;
        const int hi = nibble(sum_hi), lo = nibble(c);
        if (too_long || hi < 0 || lo < 0 || unsigned(hi * 16 + lo) != (sum & 0xFF)) {
          send_ack('-');
          out.clear();
          break;
        }
        send_ack('+');
        return true;
      }
    }
  }
}

void GdbStub::send_packet(const std::string& body) {
  if (client_ < 0) return;
  unsigned sum = 0;
  for (char c : body) sum += static_cast<unsigned char>(c);
  std::string pkt = "$" + body + "#";
  pkt += kHex[(sum >> 4) & 15];
  pkt += kHex[sum & 15];
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (::send(client_, pkt.data(), pkt.size(), MSG_NOSIGNAL) < 0) return;
    if (no_ack_) return;
    // Wait for the ack; gdb answers '+' (or '-': send again).  A client that never answers is
    // given kAckTimeoutMs, then taken as gone (the run's end must not wait for it for ever).
    // A client that sends its next packet instead has this one: the packet stays in rx_.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(kAckTimeoutMs);
    char c = 0;
    for (;;) {
      if (rx_begin_ == rx_end_ && fill(ms_until(deadline)) != Fill::data) {
        close_client();
        return;
      }
      c = rx_[rx_begin_];
      if (c == '$') return;
      ++rx_begin_;
      if (c == '+' || c == '-') break;
    }
    if (c != '-') return;
  }
}

bool GdbStub::interrupt_requested() {
  if (client_ < 0) return false;
  for (;;) {
    if (take_interrupt()) return true;
    const Fill f = fill(0);
    if (f == Fill::none) return false;
    if (f == Fill::gone) {
      close_client();  // gdb went away: the run goes on without it
      return false;
    }
  }
}

bool GdbStub::take_interrupt() {
  // Acks and noise before any packet go, as read_packet would skip them.
  while (rx_begin_ < rx_end_ && rx_[rx_begin_] != '$')
    if (rx_[rx_begin_++] == 0x03) return true;
  // A packet sent early stays for read_packet; a Ctrl-C after it is taken out from between.
  bool in_body = false;
  int sum_left = 0;
  for (std::size_t i = rx_begin_; i < rx_end_; ++i) {
    if (sum_left > 0) {
      --sum_left;
    } else if (in_body) {
      if (rx_[i] == '#') in_body = false, sum_left = 2;
    } else if (rx_[i] == '$') {
      in_body = true;
    } else if (rx_[i] == 0x03) {
      std::memmove(rx_ + i, rx_ + i + 1, rx_end_ - i - 1);
      --rx_end_;
      return true;
    }
  }
  return false;
}

void GdbStub::exited(int code) {
  if (client_ < 0) return;
  char buf[8];
  std::snprintf(buf, sizeof buf, "W%02x", code & 0xFF);
  send_packet(buf);
  close_client();
}

GdbStub::Resume GdbStub::stopped(GdbTarget& t, const StopReason& why) {
  if (client_ < 0) return Resume::detach;
  last_stop_ = why;
  if (running_) {
    send_packet(stop_reply(why));
    running_ = false;
  }
  std::string p;
  for (;;) {
    if (!read_packet(p)) {
      close_client();
      return Resume::detach;
    }
    Resume r = Resume::run;
    bool resumed = false;
    const std::string reply = handle(t, p, r, resumed);
    if (resumed) {
      if (r == Resume::detach || r == Resume::kill) {
        if (r == Resume::detach) send_packet("OK");  // gdb expects no answer to a kill
        close_client();
      } else {
        running_ = true;
      }
      return r;
    }
    send_packet(reply);
    if (p == "QStartNoAckMode") no_ack_ = true;  // its OK went with an ack; nothing after it does
  }
}

std::string GdbStub::handle(GdbTarget& t, const std::string& p, Resume& resume, bool& resumed) {
  if (p.empty()) return "";
  switch (p[0]) {
    case '?':
      return stop_reply(last_stop_);
    case 'g': {
      std::string s;
      for (unsigned n = 0; n <= 32; ++n) {
        std::uint32_t v = 0;
        t.read_register(n, v);
        s += hex_le32(v);
      }
      return s;
    }
    case 'G': {
      std::vector<std::uint8_t> b;
      if (!parse_hex_bytes(p, 1, 33 * 4, b)) return "E01";
      for (unsigned n = 0; n <= 32; ++n) t.write_register(n, le32(&b[4 * n]));
      return "OK";
    }
    case 'p': {
      std::uint32_t v = 0;
      if (!t.read_register(static_cast<unsigned>(std::strtoul(p.c_str() + 1, nullptr, 16)), v)) return "E01";
      return hex_le32(v);
    }
    case 'P': {
      char* end = nullptr;
      const unsigned n = static_cast<unsigned>(std::strtoul(p.c_str() + 1, &end, 16));
      std::vector<std::uint8_t> b;
      if (*end != '=' || !parse_hex_bytes(p, static_cast<std::size_t>(end - p.c_str()) + 1, 4, b)) return "E01";
      return t.write_register(n, le32(b.data())) ? "OK" : "E01";
    }
    case 'm': {
      std::size_t pos = 1;
      std::uint32_t addr = 0, len = 0;
      if (!parse_addr_len(p, pos, addr, len)) return "E01";
      std::vector<std::uint8_t> b(std::min<std::uint32_t>(len, 0x800));
      const std::size_t n = t.read_memory(addr, b.data(), b.size());
      return n == 0 && len != 0 ? "E14" : hex_bytes(b.data(), n);
    }
    case 'M': {
      std::size_t pos = 1;
      std::uint32_t addr = 0, len = 0;
      std::vector<std::uint8_t> b;
      if (!parse_addr_len(p, pos, addr, len) || p[pos] != ':' || !parse_hex_bytes(p, pos + 1, len, b)) return "E01";
      return t.write_memory(addr, b.data(), b.size()) == len ? "OK" : "E14";
    }
    case 'c':
    case 's':
      if (p.size() > 1) {
        std::uint32_t pc = static_cast<std::uint32_t>(std::strtoul(p.c_str() + 1, nullptr, 16));
        t.write_register(32, pc);
      }
      resume_signal_ = 0;
      resume = p[0] == 'c' ? Resume::run : Resume::step;
      resumed = true;
      return "";
    case 'Z':
    case 'z':
      if (p.size() > 3 && (p[1] == '0' || p[1] == '1') && p[2] == ',') {
        t.set_breakpoint(static_cast<std::uint32_t>(std::strtoul(p.c_str() + 3, nullptr, 16)), p[0] == 'Z');
        return "OK";
      }
      if (p.size() > 3 && p[1] >= '2' && p[1] <= '4' && p[2] == ',') {  // Z2 write, Z3 read, Z4 access; addr,len
        std::size_t pos = 3;
        std::uint32_t addr = 0, len = 0;
        if (!parse_addr_len(p, pos, addr, len)) return "E01";
        if (t.set_watchpoint(static_cast<WatchKind>(p[1] - '0'), addr, len, p[0] == 'Z')) return "OK";
        return t.has_watchpoints() ? "E01" : "";
      }
      return "";
    case 'C':  // Csig[;addr], Ssig[;addr]: what gdb resumes with after a stop with a signal (a
    case 'S':  // stopped exception: resume_signal() tells the core to take its trap, not run it again)
    {
      char* end = nullptr;
      resume_signal_ = int(std::strtoul(p.c_str() + 1, &end, 16));
      if (*end == ';') t.write_register(32, static_cast<std::uint32_t>(std::strtoul(end + 1, nullptr, 16)));
      resume = p[0] == 'C' ? Resume::run : Resume::step;
      resumed = true;
      return "";
    }
    case 'k':
      resume = Resume::kill;
      resumed = true;
      killed_ = true;
      return "";
    case 'D':
      resume = Resume::detach;
      resumed = true;
      return "";
    case 'H':
    case 'T':
      return "OK";
    case 'Q':
      return p == "QStartNoAckMode" ? "OK" : "";
    case 'v':
      if (p.rfind("vKill", 0) == 0) {
        resume = Resume::kill;
        resumed = true;
        killed_ = true;
      }
      return "";
    case 'q':
      static_assert(kPacketSize == 0x1000, "qSupported says PacketSize=1000");
      if (p.rfind("qSupported", 0) == 0) return "PacketSize=1000;qXfer:features:read+;swbreak+;QStartNoAckMode+";
      if (p.rfind("qRcmd,", 0) == 0) return monitor(t, p.substr(6));
      if (p == "qAttached") return "1";
      if (p == "qC") return "QC1";
      if (p == "qfThreadInfo") return "m1";
      if (p == "qsThreadInfo") return "l";
      if (p.rfind("qSymbol", 0) == 0) return "OK";
      if (p.rfind("qXfer:features:read:target.xml:", 0) == 0) {
        std::size_t pos = std::strlen("qXfer:features:read:target.xml:");
        std::uint32_t off = 0, len = 0;
        if (!parse_addr_len(p, pos, off, len)) return "E01";
        const std::string xml = kTargetXml;
        if (off >= xml.size()) return "l";
        const std::string part = xml.substr(off, len);
        return (off + part.size() >= xml.size() ? "l" : "m") + part;
      }
      return "";
    default:
      return "";
  }
}

std::string GdbStub::monitor(GdbTarget& t, const std::string& hex_command) {
  std::vector<std::uint8_t> b;
  if (hex_command.size() % 2 != 0 || !parse_hex_bytes(hex_command, 0, hex_command.size() / 2, b)) return "E01";
  std::string text = t.monitor(std::string(b.begin(), b.end()));
  if (text.empty()) text = t.monitor_help();  // not a command: say which there are
  if (text.empty()) return "";                // no monitor at all
  // Console output ('O', two hex digits a byte), in packets no longer than gdb was told.
  constexpr std::size_t kChunk = (kPacketSize - 1) / 2;
  for (std::size_t at = 0; at < text.size() && client_ >= 0; at += kChunk) send_packet("O" + hex_text(text.substr(at, kChunk)));
  return "OK";
}

}  // namespace lensvp::rv32
