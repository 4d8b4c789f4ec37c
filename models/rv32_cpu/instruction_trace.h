// --itrace: one line per retired instruction, within a window of the core's cycles and a size
// cap (plain C++; the core's on_retire hook feeds it):
//   <time us> <pc> <instruction bits> <symbol+offset> <disassembly> [<register written>=<value>]
//       0.060 0x00000008 00002117 _start+0x8               auipc sp, 0x2              sp=0x00002008
// Traps are not instructions and have no line (the trap warnings and --trace-bus say them).
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "rv32_cpu/elf_image.h"
#include "rv32_cpu/rv32_core.h"

namespace lensvp::rv32 {

class InstructionTrace {
 public:
  // Instructions retiring at cycles [first, last] are written, at most max_bytes in all.
  InstructionTrace(std::ostream& out, const ElfImage* image, double cycle_us, std::uint64_t first_cycle,
                   std::uint64_t last_cycle, std::uint64_t max_bytes);
  void retired(const Core& core, std::uint32_t pc, const Core::Decoded& d);

  std::uint64_t lines() const { return lines_; }
  bool truncated() const { return truncated_; }

 private:
  const std::string& function(std::uint32_t pc);  // the sized symbol holding pc (the last one found, cached)

  std::ostream& out_;
  const ElfImage* image_;
  double cycle_us_;
  std::uint64_t first_, last_, max_bytes_, bytes_ = 0, lines_ = 0;
  bool truncated_ = false;
  std::string fn_name_;
  std::uint32_t fn_lo_ = 1, fn_hi_ = 0;  // the cached function's [lo, hi)
};

}  // namespace lensvp::rv32
