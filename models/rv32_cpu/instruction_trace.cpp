#include "rv32_cpu/instruction_trace.h"

#include <cstdio>

#include "rv32_cpu/rv32_disasm.h"

namespace lensvp::rv32 {

InstructionTrace::InstructionTrace(std::ostream& out, const ElfImage* image, double cycle_us, std::uint64_t first_cycle,
                                   std::uint64_t last_cycle, std::uint64_t max_bytes)
    : out_(out), image_(image), cycle_us_(cycle_us), first_(first_cycle), last_(last_cycle), max_bytes_(max_bytes) {
  out_ << "# time_us pc insn symbol disassembly written\n";
}

std::string InstructionTrace::symbol(std::uint32_t pc) {
  if (!(pc >= fn_lo_ && pc < fn_hi_)) {  // a linear search of the symbols only when the function changes
    fn_name_.clear();
    fn_lo_ = 1, fn_hi_ = 0;
    if (image_)
      for (const auto& [name, s] : image_->symbols)
        if (s.size && pc >= s.addr && pc - s.addr < s.size) {
          fn_name_ = name, fn_lo_ = s.addr, fn_hi_ = s.addr + s.size;
          break;
        }
    if (fn_name_.empty()) return "";
  }
  char buf[24];
  std::snprintf(buf, sizeof buf, "+0x%x", pc - fn_lo_);
  return fn_name_ + buf;
}

void InstructionTrace::retired(const Core& core, std::uint32_t pc, const Core::Decoded& d) {
  const std::uint64_t c = core.cycles();
  if (c < first_ || c > last_ || truncated_) return;
  char head[64], tail[40] = "";
  std::snprintf(head, sizeof head, "%12.3f 0x%08x %0*x ", double(c) * cycle_us_, pc, d.len == 2 ? 4 : 8,
                d.len == 2 ? d.raw & 0xFFFF : d.raw);
  if (const unsigned rd = written_register(d))
    std::snprintf(tail, sizeof tail, " %s=0x%08x", abi_name(rd), core.reg(rd));
  std::string sym = symbol(pc);
  if (sym.size() < 24) sym.resize(24, ' ');
  std::string dis = disassemble(d, pc);
  if (tail[0] && dis.size() < 26) dis.resize(26, ' ');  // (no trailing blanks on a line that writes none)
  const std::string line = std::string(head) + sym + " " + dis + tail + "\n";
  if (bytes_ + line.size() > max_bytes_) {
    truncated_ = true;
    out_ << "# truncated: --trace-max-mb reached\n";
    return;
  }
  bytes_ += line.size();
  ++lines_;
  out_ << line;
}

}  // namespace lensvp::rv32
