#include "rv32_cpu/instruction_trace.h"

#include <algorithm>
#include <cstdio>

#include "rv32_cpu/rv32_disasm.h"

namespace lensvp::rv32 {

InstructionTrace::InstructionTrace(std::ostream& out, const ElfImage* image, double cycle_us, std::uint64_t first_cycle,
                                   std::uint64_t last_cycle, std::uint64_t max_bytes)
    : out_(out), image_(image), cycle_us_(cycle_us), first_(first_cycle), last_(last_cycle), max_bytes_(max_bytes) {
  out_ << "# time_us pc insn symbol disassembly written\n";
}

const std::string& InstructionTrace::function(std::uint32_t pc) {
  if (!(pc >= fn_lo_ && pc < fn_hi_)) {  // a linear search of the symbols only when the function changes
    fn_name_.clear();
    fn_lo_ = 1, fn_hi_ = 0;
    if (image_)
      for (const auto& [name, s] : image_->symbols)
        if (s.size && pc >= s.addr && pc - s.addr < s.size) {
          fn_name_ = name, fn_lo_ = s.addr, fn_hi_ = s.addr + s.size;
          break;
        }
  }
  return fn_name_;
}

void InstructionTrace::retired(const Core& core, std::uint32_t pc, const Core::Decoded& d) {
  const std::uint64_t c = core.cycles();
  if (c < first_ || c > last_ || truncated_) return;
  char sym[64] = "", dis[80], line[256];
  if (const std::string& fn = function(pc); !fn.empty()) std::snprintf(sym, sizeof sym, "%s+0x%x", fn.c_str(), pc - fn_lo_);
  disassemble(d, pc, dis, sizeof dis);
  const unsigned rd = written_register(d);
  const unsigned bits = d.len == 2 ? d.raw & 0xFFFF : d.raw;
  // The time as integers (printf's floating point was a quarter of the trace's cost): us.ns
  const auto ns = static_cast<unsigned long long>(double(c) * cycle_us_ * 1e3 + 0.5);
  const int n = rd ? std::snprintf(line, sizeof line, "%8llu.%03llu 0x%08x %0*x %-24s %-26s %s=0x%08x\n", ns / 1000,
                                   ns % 1000, pc, d.len == 2 ? 4 : 8, bits, sym, dis, abi_name(rd), core.reg(rd))
                   : std::snprintf(line, sizeof line, "%8llu.%03llu 0x%08x %0*x %-24s %s\n", ns / 1000, ns % 1000, pc,
                                   d.len == 2 ? 4 : 8, bits, sym, dis);
  const std::size_t len = n < 0 ? 0 : std::min<std::size_t>(std::size_t(n), sizeof line - 1);
  if (bytes_ + len > max_bytes_) {
    truncated_ = true;
    out_ << "# truncated: --trace-max-mb reached\n";
    return;
  }
  bytes_ += len;
  ++lines_;
  out_.write(line, std::streamsize(len));
}

}  // namespace lensvp::rv32
