#include "uart/uart16550.h"

#include <algorithm>
#include <cmath>

namespace lensvp::uart {

Uart16550::Uart16550(double clock_hz) : clock_hz_(clock_hz) {}

double Uart16550::baud() const { return clock_hz_ / (16.0 * std::max<unsigned>(divisor_, 1)); }

std::uint64_t Uart16550::char_time_ps() const {
  const unsigned bits = 1 + (5 + (lcr_ & 3u)) + ((lcr_ >> 3) & 1u) + ((lcr_ & 4u) ? 2 : 1);
  // (divisor 0 stops a real 16550's baud generator; taken as 1 so time still passes)
  return static_cast<std::uint64_t>(std::llround(bits * 16.0 * std::max<unsigned>(divisor_, 1) / clock_hz_ * 1e12));
}

unsigned Uart16550::tx_pending(std::uint64_t now_ps) const {
  if (tx_free_at_ <= now_ps) return 0;
  const std::uint64_t t = char_time_ps();
  return static_cast<unsigned>((tx_free_at_ - now_ps + t - 1) / t);
}

bool Uart16550::rx_ready(std::uint64_t now_ps) const {
  return rx_next_ < rx_.size() && now_ps >= rx_last_read_ + char_time_ps();
}

std::uint8_t Uart16550::lsr(std::uint64_t now_ps) const {
  const unsigned pending = tx_pending(now_ps);
  std::uint8_t v = 0;
  if (rx_ready(now_ps)) v |= kLsrDr;
  if (pending <= 1) v |= kLsrThre;  // the FIFO is empty (the shift register may still be busy)
  if (pending == 0) v |= kLsrTemt;
  return v;
}

bool Uart16550::peek(unsigned offset, std::uint64_t now_ps, std::uint8_t& v) const {
  const bool dlab = lcr_ & kLcrDlab;
  switch (offset) {
    case kRbrThr: v = dlab ? std::uint8_t(divisor_) : rx_ready(now_ps) ? std::uint8_t(rx_[rx_next_]) : 0; return true;
    case kIer: v = dlab ? std::uint8_t(divisor_ >> 8) : ier_; return true;
    case kIirFcr: v = std::uint8_t(0x01 | (fifo_on_ ? 0xC0 : 0)); return true;  // [0] = 1: no interrupt pending
    case kLcr: v = lcr_; return true;
    case kMcr: v = mcr_; return true;
    case kLsr: v = lsr(now_ps); return true;
    case kMsr: v = 0xB0; return true;
    case kScr: v = scr_; return true;
    default: return false;
  }
}

bool Uart16550::read(unsigned offset, std::uint64_t now_ps, std::uint8_t& v) {
  if (!peek(offset, now_ps, v)) return false;
  if (offset == kRbrThr && !(lcr_ & kLcrDlab) && rx_ready(now_ps)) {
    ++rx_next_;
    rx_last_read_ = now_ps;
  }
  return true;
}

bool Uart16550::write(unsigned offset, std::uint64_t now_ps, std::uint8_t v) {
  const bool dlab = lcr_ & kLcrDlab;
  switch (offset) {
    case kRbrThr:
      if (dlab) {
        divisor_ = std::uint16_t((divisor_ & 0xFF00) | v);
      } else if (tx_pending(now_ps) > (fifo_on_ ? kFifoDepth : 1u)) {
        ++tx_dropped_;  // the FIFO and the shift register are full: a real 16550 loses it too
      } else {
        tx_free_at_ = std::max(tx_free_at_, now_ps) + char_time_ps();
        ++tx_bytes_;
        if (on_transmit) on_transmit(std::uint8_t(v & ((1u << (5 + (lcr_ & 3u))) - 1)));
      }
      return true;
    case kIer:
      if (dlab)
        divisor_ = std::uint16_t((divisor_ & 0x00FF) | (v << 8));
      else
        ier_ = v & 0x0F;
      return true;
    case kIirFcr:
      fifo_on_ = v & kFcrEnable;
      if (v & kFcrClearTx) tx_free_at_ = std::min(tx_free_at_, now_ps + (tx_pending(now_ps) ? char_time_ps() : 0));
      return true;  // (clearing RX: the next byte still arrives as described; nothing is buffered)
    case kLcr: lcr_ = v; return true;
    case kMcr: mcr_ = v & 0x1F; return true;
    case kLsr: case kMsr: return true;  // factory test registers: writes ignored
    case kScr: scr_ = v; return true;
    default: return false;
  }
}

}  // namespace lensvp::uart
