// The 16550 UART's registers and line timing in plain C++ (no SystemC): what a driver sees at
// byte offsets 0..7 (reg-shift 0) and when each character is on the line.  Times are
// picoseconds of simulated time; the SystemC wrapper (uart.h) hands them in.
//
//   0 RBR (read) / THR (write) / DLL (LCR.DLAB)   4 MCR (stored; loopback not modelled)
//   1 IER / DLM (DLAB)                            5 LSR: [0] DR, [1] OE, [5] THRE, [6] TEMT
//   2 IIR (read: no interrupt) / FCR (write)      6 MSR: CTS, DSR, DCD asserted (0xB0)
//   3 LCR: [1:0] word length - 5, [2] 2 stop      7 SCR (scratch)
//          bits, [3] parity, [7] DLAB
//
// Reset: what a boot loader leaves (8N1, divisor 1 of the 1.8432 MHz UART clock = 115200
// baud, FIFOs on), so firmware may print without programming the UART.  Transmit: a
// character occupies the line for (1 start + data + parity + stop) x 16 x divisor UART
// clocks; the 16-byte FIFO (1 byte with FCR[0] off) plus the shift register hold what is not
// yet sent, LSR.THRE = the FIFO is empty, TEMT = the line is idle; a byte written to a full
// FIFO is dropped (counted, LSR.OE is not the transmit side's: the drop is a counter only).
// Receive: the console input's bytes, each arriving one character time after the previous
// one was read (the first: one character time after reset) - a sender that waits for room,
// so nothing is lost; LSR.DR = one has arrived and is unread; RBR with none reads 0.  IER is stored but no interrupt line leaves the UART (the board has no interrupt
// controller for it): drivers poll.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

namespace lensvp::uart {

constexpr unsigned kRbrThr = 0, kIer = 1, kIirFcr = 2, kLcr = 3, kMcr = 4, kLsr = 5, kMsr = 6, kScr = 7;
constexpr std::uint8_t kLsrDr = 0x01, kLsrThre = 0x20, kLsrTemt = 0x40;
constexpr std::uint8_t kLcrDlab = 0x80, kFcrEnable = 0x01, kFcrClearRx = 0x02, kFcrClearTx = 0x04;
constexpr unsigned kFifoDepth = 16;

class Uart16550 {
 public:
  // clock_hz: the UART's reference clock (baud = clock / (16 x divisor)).
  explicit Uart16550(double clock_hz = 1.8432e6);

  // A byte access at `offset` (0..7) at time `now_ps`.  false: no such register.
  bool read(unsigned offset, std::uint64_t now_ps, std::uint8_t& value);
  bool write(unsigned offset, std::uint64_t now_ps, std::uint8_t value);
  // The register's value without side effects (a debugger's read: RBR is not consumed).
  bool peek(unsigned offset, std::uint64_t now_ps, std::uint8_t& value) const;

  // The console: every transmitted byte (masked to the word length), as it is written.
  std::function<void(std::uint8_t)> on_transmit;
  void set_receive_data(std::string bytes) { rx_ = std::move(bytes); }

  std::uint64_t char_time_ps() const;  // one character on the line at the current settings
  double baud() const;
  std::uint64_t transmitted() const { return tx_bytes_; }
  std::uint64_t dropped() const { return tx_dropped_; }
  std::uint64_t received() const { return rx_next_; }
  std::uint64_t receive_pending() const { return rx_.size() - rx_next_; }

 private:
  unsigned tx_pending(std::uint64_t now_ps) const;  // characters not yet fully sent
  bool rx_ready(std::uint64_t now_ps) const;
  std::uint8_t lsr(std::uint64_t now_ps) const;

  double clock_hz_;
  std::uint16_t divisor_ = 1;
  std::uint8_t ier_ = 0, lcr_ = 0x03, mcr_ = 0, scr_ = 0;
  bool fifo_on_ = true;
  std::uint64_t tx_free_at_ = 0;  // when the last accepted character has left the line
  std::uint64_t tx_bytes_ = 0, tx_dropped_ = 0;
  std::string rx_;
  std::size_t rx_next_ = 0;       // the next unread byte
  std::uint64_t rx_last_read_ = 0;  // when the last byte was read (the next arrives a character later)
};

}  // namespace lensvp::uart
