// A RISC-V firmware image read from an ELF file: the loadable segments (program headers) and
// the symbol table (the platform finds its boot block and the firmware's state by name).
// Plain C++; every refusal is a std::invalid_argument naming the file, what is wrong and what
// is allowed.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace lensvp::rv32 {

struct ElfImage {
  struct Segment {
    std::uint32_t addr = 0;             // physical address (p_paddr)
    std::uint32_t mem_size = 0;         // bytes in memory; past bytes.size() it is zero-filled
    std::uint32_t flags = 0;            // p_flags: PF_R | PF_W | PF_X
    std::vector<std::uint8_t> bytes;    // p_filesz bytes from the file
  };
  struct Symbol {
    std::uint32_t addr = 0, size = 0;
  };
  std::string path;
  std::uint32_t entry = 0;
  std::vector<Segment> segments;           // PT_LOAD with p_memsz > 0
  std::map<std::string, Symbol> symbols;   // STT_OBJECT / STT_FUNC / STT_NOTYPE with names
  struct Section {
    std::string name;
    std::uint32_t addr = 0, size = 0;
  };
  std::vector<Section> sections;           // SHF_ALLOC sections with a name (for messages)

  // Reads an executable ELF32 little-endian RISC-V file with the soft-float ABI.
  static ElfImage read(const std::string& path);
  // Refuses a segment (or the entry point) outside [base, base + size).
  void check_fits(std::uint32_t base, std::uint32_t size) const;
  const Symbol* find(const std::string& name) const;
  // The function containing addr ("" when none): for messages.
  std::string function_at(std::uint32_t addr) const;
  // The section holding addr ("" when none): for messages.
  std::string section_at(std::uint32_t addr) const;
};

}  // namespace lensvp::rv32
