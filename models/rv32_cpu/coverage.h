// --coverage FILE.info: how often each instruction of the image ran, mapped to source lines
// in the lcov tracefile format (Debian's lcov/genhtml read it).  Counting is plain C++ (the
// core's on_retire hook feeds count()); the addresses' source lines come from the ELF's DWARF
// line table through binutils' addr2line for the image's architecture.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "rv32_cpu/elf_image.h"

namespace lensvp::rv32 {

// file:line of each address (DWARF line table), from `addr2line -e ELF` (one process for all);
// an address without one is absent.  std::runtime_error when addr2line cannot be run.
std::map<std::uint32_t, std::pair<std::string, unsigned>> source_lines(const std::string& addr2line,
                                                                       const std::string& elf,
                                                                       const std::vector<std::uint32_t>& addresses);
// The addr2line for rv32 images: riscv64-unknown-elf-addr2line on PATH ("" when none).
std::string find_addr2line();

class Coverage {
 public:
  Coverage(std::uint32_t ram_base, std::uint32_t ram_size) : base_(ram_base), counts_(ram_size / 2 + 1, 0) {}
  void count(std::uint32_t pc) {
    const std::uint32_t off = pc - base_;
    if (off / 2 < counts_.size()) ++counts_[off / 2];
  }
  std::uint64_t at(std::uint32_t pc) const {
    const std::uint32_t off = pc - base_;
    return off / 2 < counts_.size() ? counts_[off / 2] : 0;
  }
  // The lcov tracefile (TN, SF, FN/FNDA/FNF/FNH, DA, LF/LH per source file) for the image's
  // executable segments: a line's count is the most any of its instructions ran.
  std::string lcov(const ElfImage& image, const std::string& addr2line, const std::string& test_name) const;
  // Lines with code and lines run, over every file (for the stats and the summary).
  struct Summary {
    std::size_t files = 0, lines = 0, lines_hit = 0, functions = 0, functions_hit = 0;
  };
  const Summary& summary() const { return summary_; }

 private:
  std::uint32_t base_;
  std::vector<std::uint64_t> counts_;  // per halfword of the RAM
  mutable Summary summary_;
};

}  // namespace lensvp::rv32
