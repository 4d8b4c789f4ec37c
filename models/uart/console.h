// The console: the UART's transmitted bytes as a terminal would show them.  To a stream of
// the user's (stdout) each line gets a prefix, so firmware output stands apart from the
// tool's; to a file (--console FILE) the bytes go as sent.  Either way at most `max_bytes`
// are kept (a firmware printing in a loop cannot fill the disk): past it, a count.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

namespace lensvp::models {

class Console {
 public:
  Console(std::ostream& out, std::string line_prefix, std::uint64_t max_bytes = 64ull << 20);
  void put(std::uint8_t c);
  // At the end of the run: a last line without its '\n' is ended (prefixed output only).
  void flush();
  std::uint64_t bytes() const { return bytes_; }
  std::uint64_t cut() const { return cut_; }  // bytes past max_bytes, not written

 private:
  std::ostream& out_;
  std::string prefix_;
  std::uint64_t max_bytes_, bytes_ = 0, cut_ = 0;
  bool at_line_start_ = true;
};

}  // namespace lensvp::models
