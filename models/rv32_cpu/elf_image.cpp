#include "rv32_cpu/elf_image.h"

#include "common/hex.h"
#include "fileio/safe_file.h"

#include <elf.h>

#include <cstring>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace lensvp::rv32 {

namespace {

using models::hex32;

template <typename T>
T at(const std::vector<std::uint8_t>& file, std::uint64_t off, const std::string& path, const char* what) {
  if (off > file.size() || sizeof(T) > file.size() - off)
    throw std::invalid_argument(path + ": truncated ELF (" + what + " at offset " + std::to_string(off) +
                                " is past the end of the file)");
  T v;
  std::memcpy(&v, file.data() + off, sizeof(T));
  return v;
}

}  // namespace

ElfImage ElfImage::read(const std::string& path) {
  constexpr std::size_t kMaxFileBytes = 16u << 20;
  // Bounded and regular: an image is at most a few hundred KiB (the RAM is 8 KiB, debug
  // sections add more); a FIFO would block, /dev/zero would never end.
  std::string bytes;
  try {
    bytes = fileio::read_bounded(path, "--firmware image", kMaxFileBytes);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + " (give an rv32 ELF file or 'host')");
  }
  const std::vector<std::uint8_t> file(bytes.begin(), bytes.end());
  if (file.size() < EI_NIDENT || std::memcmp(file.data(), ELFMAG, SELFMAG) != 0)
    throw std::invalid_argument(path + ": not an ELF file (expected an rv32imc executable built from sw/)");
  if (file[EI_CLASS] != ELFCLASS32 || file[EI_DATA] != ELFDATA2LSB)
    throw std::invalid_argument(path + ": not a 32-bit little-endian ELF (the core is rv32imc)");
  const auto eh = at<Elf32_Ehdr>(file, 0, path, "the ELF header");
  if (eh.e_machine != EM_RISCV)
    throw std::invalid_argument(path + ": ELF for machine " + std::to_string(eh.e_machine) +
                                ", not RISC-V (243): the core runs rv32imc");
  if (eh.e_type != ET_EXEC) throw std::invalid_argument(path + ": not an executable ELF (link it with sw/hal/lensvp_rv32.ld)");
  if ((eh.e_flags & EF_RISCV_FLOAT_ABI) != EF_RISCV_FLOAT_ABI_SOFT || (eh.e_flags & EF_RISCV_RVE))
    throw std::invalid_argument(path + ": built for another ABI (flags " + hex32(eh.e_flags) +
                                "); the core runs -march=rv32imc -mabi=ilp32");
  if (eh.e_phnum == 0 || eh.e_phentsize != sizeof(Elf32_Phdr))
    throw std::invalid_argument(path + ": no program headers to load");

  ElfImage img;
  img.path = path;
  img.entry = eh.e_entry;
  for (unsigned i = 0; i < eh.e_phnum; ++i) {
    const auto ph = at<Elf32_Phdr>(file, std::uint64_t(eh.e_phoff) + i * sizeof(Elf32_Phdr), path, "a program header");
    if (ph.p_type != PT_LOAD || ph.p_memsz == 0) continue;
    if (ph.p_filesz > ph.p_memsz) throw std::invalid_argument(path + ": a segment's file size exceeds its memory size");
    if (ph.p_offset > file.size() || ph.p_filesz > file.size() - ph.p_offset)
      throw std::invalid_argument(path + ": truncated ELF (a segment's bytes are past the end of the file)");
    Segment s;
    s.addr = ph.p_paddr;
    s.mem_size = ph.p_memsz;
    s.flags = ph.p_flags;
    s.bytes.assign(file.begin() + ph.p_offset, file.begin() + ph.p_offset + ph.p_filesz);
    img.segments.push_back(std::move(s));
  }
  if (img.segments.empty()) throw std::invalid_argument(path + ": no loadable segment");

  // Symbols (optional: a stripped image boots, but the platform cannot find its state).
  // The ELF specification allows one symbol table a file: a second is refused (a crafted image
  // with thousands of tables, each over the same symbols, took the reader quadratic time).
  if (eh.e_shoff != 0 && eh.e_shentsize == sizeof(Elf32_Shdr)) {
    bool have_symtab = false;
    const Elf32_Shdr* names = nullptr;  // the section-name string table
    Elf32_Shdr shstr{};
    if (eh.e_shstrndx != SHN_UNDEF && eh.e_shstrndx < eh.e_shnum) {
      shstr = at<Elf32_Shdr>(file, std::uint64_t(eh.e_shoff) + eh.e_shstrndx * sizeof(Elf32_Shdr), path, "a section header");
      if (shstr.sh_type == SHT_STRTAB && std::uint64_t(shstr.sh_offset) + shstr.sh_size <= file.size()) names = &shstr;
    }
    for (unsigned i = 0; i < eh.e_shnum; ++i) {
      const auto sh = at<Elf32_Shdr>(file, std::uint64_t(eh.e_shoff) + i * sizeof(Elf32_Shdr), path, "a section header");
      if (names && (sh.sh_flags & SHF_ALLOC) && sh.sh_size && sh.sh_name < names->sh_size && img.sections.size() < 256) {
        const char* n = reinterpret_cast<const char*>(file.data() + names->sh_offset + sh.sh_name);
        const std::size_t len = strnlen(n, names->sh_size - sh.sh_name);
        if (len && len < names->sh_size - sh.sh_name) img.sections.push_back(Section{std::string(n, len), sh.sh_addr, sh.sh_size});
      }
      if (sh.sh_type != SHT_SYMTAB || sh.sh_entsize != sizeof(Elf32_Sym) || sh.sh_link >= eh.e_shnum) continue;
      if (have_symtab)
        throw std::invalid_argument(path + ": more than one symbol table (section " + std::to_string(i) +
                                    "; the ELF specification allows one)");
      have_symtab = true;
      if (std::uint64_t(sh.sh_offset) + sh.sh_size > file.size())
        throw std::invalid_argument(path + ": truncated ELF (the symbol table is past the end of the file)");
      const auto strtab =
          at<Elf32_Shdr>(file, std::uint64_t(eh.e_shoff) + sh.sh_link * sizeof(Elf32_Shdr), path, "a section header");
      for (std::uint32_t n = 0; n < sh.sh_size / sizeof(Elf32_Sym); ++n) {
        const auto sym = at<Elf32_Sym>(file, std::uint64_t(sh.sh_offset) + n * sizeof(Elf32_Sym), path, "a symbol");
        const unsigned type = ELF32_ST_TYPE(sym.st_info);
        if ((type != STT_OBJECT && type != STT_FUNC && type != STT_NOTYPE) || sym.st_name == 0) continue;
        const std::uint64_t name_off = std::uint64_t(strtab.sh_offset) + sym.st_name;
        if (name_off >= file.size()) continue;
        const char* name = reinterpret_cast<const char*>(file.data() + name_off);
        const std::size_t len = strnlen(name, file.size() - name_off);
        if (len == 0 || len == file.size() - name_off) continue;
        img.symbols.emplace(std::string(name, len), Symbol{sym.st_value, sym.st_size});
      }
    }
  }
  return img;
}

void ElfImage::check_fits(std::uint32_t base, std::uint32_t size) const {
  const std::string ram = "the RAM [" + hex32(base) + ", " + hex32(std::uint64_t(base) + size - 1) + "] (" +
                          std::to_string(size / 1024) + " KiB)";
  for (const Segment& s : segments) {
    if (s.addr < base || s.mem_size > size || s.addr - base > size - s.mem_size)
      throw std::invalid_argument(path + ": segment at " + hex32(s.addr) + " (" + std::to_string(s.mem_size) +
                                  " bytes) does not fit " + ram);
  }
  if (entry < base || entry - base >= size)
    throw std::invalid_argument(path + ": entry point " + hex32(entry) + " is outside " + ram);
  if (entry & 1)
    throw std::invalid_argument(path + ": entry point " + hex32(entry) +
                                " is odd (rv32imc instructions are at even addresses)");
}

const ElfImage::Symbol* ElfImage::find(const std::string& name) const {
  auto it = symbols.find(name);
  return it == symbols.end() ? nullptr : &it->second;
}

std::string ElfImage::section_at(std::uint32_t addr) const {
  for (const Section& s : sections)
    if (addr >= s.addr && addr - s.addr < s.size) return s.name;
  return "";
}

std::string ElfImage::function_at(std::uint32_t addr) const {
  for (const auto& [name, s] : symbols)
    if (s.size && addr >= s.addr && addr - s.addr < s.size) return name;
  return "";
}

}  // namespace lensvp::rv32
