#include "uart/console.h"

namespace lensvp::models {

Console::Console(std::ostream& out, std::string line_prefix, std::uint64_t max_bytes)
    : out_(out), prefix_(std::move(line_prefix)), max_bytes_(max_bytes) {}

void Console::put(std::uint8_t c) {
  if (bytes_ >= max_bytes_) {
    ++cut_;
    return;
  }
  ++bytes_;
  if (!prefix_.empty()) {
    if (c == '\r') return;  // a terminal's carriage return: the prefixed lines end at '\n'
    if (at_line_start_) out_ << prefix_;
    at_line_start_ = c == '\n';
  }
  out_.put(static_cast<char>(c));
  if (c == '\n' && !prefix_.empty()) out_.flush();  // a line at a time, in order with the run's messages
}

void Console::flush() {
  if (!prefix_.empty() && !at_line_start_) out_ << '\n';
  at_line_start_ = true;
  out_.flush();
}

}  // namespace lensvp::models
