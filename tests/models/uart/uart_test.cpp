// The console UART: the 16550 registers and line timing (plain C++), the TLM model on a bus,
// and the console writer.  Each test is its own process (ctest).
#include <gtest/gtest.h>

#include <sstream>

#include <tlm_utils/simple_initiator_socket.h>

#include "uart/console.h"
#include "uart/uart.h"
#include "uart/uart16550.h"

using namespace lensvp;
using uart::Uart16550;

namespace {
// 8N1 at 115200 baud: 10 bits x 16 x divisor 1 / 1.8432 MHz = 86.806 us.
constexpr std::uint64_t kChar = 86805556;  // ps

std::uint8_t lsr(Uart16550& u, std::uint64_t t) {
  std::uint8_t v = 0;
  EXPECT_TRUE(u.read(uart::kLsr, t, v));
  return v;
}
}  // namespace

TEST(Uart16550, ResetIs8N1At115200WithTheFifoOnAndTheLineIdle) {
  Uart16550 u;
  EXPECT_DOUBLE_EQ(u.baud(), 115200.0);
  EXPECT_EQ(u.char_time_ps(), kChar);
  std::uint8_t v = 0;
  ASSERT_TRUE(u.read(uart::kLcr, 0, v));
  EXPECT_EQ(v, 0x03);
  ASSERT_TRUE(u.read(uart::kIirFcr, 0, v));
  EXPECT_EQ(v, 0xC1) << "FIFOs on, no interrupt pending";
  EXPECT_EQ(lsr(u, 0), uart::kLsrThre | uart::kLsrTemt);
  EXPECT_FALSE(u.read(8, 0, v)) << "offsets past SCR are no register";
}

TEST(Uart16550, TransmitTakesACharacterTimeAndTheFifoHoldsSixteen) {
  Uart16550 u;
  std::string sent;
  u.on_transmit = [&](std::uint8_t c) { sent += char(c); };
  // 18 bytes at t = 0: the shift register takes one, the FIFO 16, the 18th is dropped.
  for (int i = 0; i < 18; ++i) ASSERT_TRUE(u.write(uart::kRbrThr, 0, std::uint8_t('a' + i)));
  EXPECT_EQ(u.transmitted(), 17u);
  EXPECT_EQ(u.dropped(), 1u);
  EXPECT_EQ(sent, "abcdefghijklmnopq");
  EXPECT_EQ(lsr(u, 0) & (uart::kLsrThre | uart::kLsrTemt), 0) << "FIFO full";
  // THRE when only the shift register is busy (16 characters later), TEMT when the line is idle.
  EXPECT_EQ(lsr(u, 16 * kChar - 1) & uart::kLsrThre, 0);
  EXPECT_EQ(lsr(u, 16 * kChar) & (uart::kLsrThre | uart::kLsrTemt), uart::kLsrThre);
  EXPECT_EQ(lsr(u, 17 * kChar), uart::kLsrThre | uart::kLsrTemt);
}

TEST(Uart16550, TheDivisorAndTheLineFormatSetTheCharacterTime) {
  Uart16550 u;
  ASSERT_TRUE(u.write(uart::kLcr, 0, uart::kLcrDlab | 0x03));
  ASSERT_TRUE(u.write(uart::kRbrThr, 0, 12));  // DLL: 9600 baud
  ASSERT_TRUE(u.write(uart::kIer, 0, 0));      // DLM
  ASSERT_TRUE(u.write(uart::kLcr, 0, 0x03 | 0x04 | 0x08));  // 8 data, 2 stop, parity: 12 bits
  EXPECT_DOUBLE_EQ(u.baud(), 9600.0);
  EXPECT_EQ(u.char_time_ps(), std::uint64_t(12 * 16 * 12 / 1.8432e6 * 1e12 + 0.5));
  // A 7-bit line (LCR[1:0] = 2) masks what is sent to 7 bits.
  std::uint8_t last = 0;
  u.on_transmit = [&](std::uint8_t c) { last = c; };
  ASSERT_TRUE(u.write(uart::kLcr, 0, 0x02));
  ASSERT_TRUE(u.write(uart::kRbrThr, 0, 0xC1));
  EXPECT_EQ(last, 0x41);
}

TEST(Uart16550, ReceivedBytesArriveACharacterAfterThePreviousWasRead) {
  Uart16550 u;
  u.set_receive_data("hi");
  std::uint8_t v = 0xFF;
  EXPECT_EQ(lsr(u, kChar - 1) & uart::kLsrDr, 0) << "the first byte takes a character time";
  ASSERT_TRUE(u.read(uart::kRbrThr, kChar - 1, v));
  EXPECT_EQ(v, 0) << "no byte: RBR reads 0 and consumes nothing";
  EXPECT_EQ(lsr(u, kChar) & uart::kLsrDr, uart::kLsrDr);
  ASSERT_TRUE(u.peek(uart::kRbrThr, kChar, v));
  EXPECT_EQ(v, 'h');
  EXPECT_EQ(u.received(), 0u) << "peek (a debugger) consumes nothing";
  ASSERT_TRUE(u.read(uart::kRbrThr, 5 * kChar, v));
  EXPECT_EQ(v, 'h');
  EXPECT_EQ(lsr(u, 6 * kChar - 1) & uart::kLsrDr, 0) << "the next one follows the read by a character";
  ASSERT_TRUE(u.read(uart::kRbrThr, 6 * kChar, v));
  EXPECT_EQ(v, 'i');
  EXPECT_EQ(u.received(), 2u);
  EXPECT_EQ(u.receive_pending(), 0u);
  EXPECT_EQ(lsr(u, 100 * kChar) & uart::kLsrDr, 0);
}

TEST(Console, PrefixesEachLineOnAStreamAndWritesBytesAsSentToAFile) {
  std::ostringstream term, file;
  models::Console on_term(term, "console| "), to_file(file, "");
  for (char c : std::string("a\r\nb\nlast")) on_term.put(std::uint8_t(c)), to_file.put(std::uint8_t(c));
  on_term.flush();
  to_file.flush();
  EXPECT_EQ(term.str(), "console| a\nconsole| b\nconsole| last\n");
  EXPECT_EQ(file.str(), "a\r\nb\nlast");
}

TEST(Console, StopsAtItsLimitAndCountsTheRest) {
  std::ostringstream out;
  models::Console c(out, "", 4);
  for (char ch : std::string("abcdefg")) c.put(std::uint8_t(ch));
  EXPECT_EQ(out.str(), "abcd");
  EXPECT_EQ(c.bytes(), 4u);
  EXPECT_EQ(c.cut(), 3u);
}

namespace {
struct Master : sc_core::sc_module {
  tlm_utils::simple_initiator_socket<Master> bus{"bus"};
  explicit Master(sc_core::sc_module_name n) : sc_module(n) {}
  tlm::tlm_response_status access(tlm::tlm_command cmd, std::uint64_t addr, unsigned len, std::uint8_t* data,
                                  sc_core::sc_time& delay) {
    tlm::tlm_generic_payload gp;
    gp.set_command(cmd);
    gp.set_address(addr);
    gp.set_data_ptr(data);
    gp.set_data_length(len);
    gp.set_streaming_width(len);
    gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    bus->b_transport(gp, delay);
    return gp.get_response_status();
  }
};
}  // namespace

TEST(UartModel, ByteAccessesTakeABusCycleAndSeeTheAnnotatedTime) {
  Master m("m");
  models::Uart u("uart", models::Clock{"cpu", 50});
  m.bus.bind(u.bus);
  std::string sent;
  u.regs().on_transmit = [&](std::uint8_t c) { sent += char(c); };
  sc_core::sc_start(sc_core::SC_ZERO_TIME);
  std::uint8_t b = 'x';
  sc_core::sc_time d = sc_core::SC_ZERO_TIME;
  EXPECT_EQ(m.access(tlm::TLM_WRITE_COMMAND, uart::kRbrThr, 1, &b, d), tlm::TLM_OK_RESPONSE);
  EXPECT_EQ(d, sc_core::sc_time(20, sc_core::SC_NS));
  EXPECT_EQ(sent, "x");
  // 50 us of annotated time later the character is still on the line (86.8 us): TEMT is 0.
  d = sc_core::sc_time(50, sc_core::SC_US);
  EXPECT_EQ(m.access(tlm::TLM_READ_COMMAND, uart::kLsr, 1, &b, d), tlm::TLM_OK_RESPONSE);
  EXPECT_EQ(b & uart::kLsrTemt, 0);
  d = sc_core::sc_time(100, sc_core::SC_US);
  EXPECT_EQ(m.access(tlm::TLM_READ_COMMAND, uart::kLsr, 1, &b, d), tlm::TLM_OK_RESPONSE);
  EXPECT_EQ(b & uart::kLsrTemt, uart::kLsrTemt);
  std::uint8_t word[4] = {};
  EXPECT_EQ(m.access(tlm::TLM_READ_COMMAND, uart::kLsr, 4, word, d), tlm::TLM_BURST_ERROR_RESPONSE)
      << "a word access is no 16550 access";
  EXPECT_EQ(m.access(tlm::TLM_READ_COMMAND, 0x10, 1, word, d), tlm::TLM_ADDRESS_ERROR_RESPONSE);
}
