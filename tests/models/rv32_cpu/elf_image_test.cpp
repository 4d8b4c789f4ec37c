// The ELF reader on the firmware image the build made, and on damaged copies of it.
#include <gtest/gtest.h>

#include <elf.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

#include "rv32_cpu/elf_image.h"

using lensvp::rv32::ElfImage;

namespace {

std::vector<char> image_bytes() {
  std::ifstream in(LENSVP_FW_ELF, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Writes a copy of the image changed by `edit` and returns the error reading it gives.
template <typename F>
std::string error_of(const char* name, F edit) {
  std::vector<char> b = image_bytes();
  edit(b);
  std::ofstream(name, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
  try {
    ElfImage::read(name);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

class Rv32Elf : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::string(LENSVP_FW_ELF).empty()) GTEST_SKIP() << "no rv32 image (riscv64-unknown-elf-gcc missing)";
  }
};

}  // namespace

TEST_F(Rv32Elf, TheFirmwareImageHasItsSegmentEntryAndSymbols) {
  const ElfImage img = ElfImage::read(LENSVP_FW_ELF);
  EXPECT_EQ(img.entry, 0u) << "reset at the start of the RAM";
  ASSERT_FALSE(img.segments.empty());
  EXPECT_EQ(img.segments[0].addr, 0u);
  std::uint32_t end = 0;
  for (const auto& s : img.segments) {
    EXPECT_LE(s.bytes.size(), s.mem_size);
    end = std::max(end, s.addr + s.mem_size);
  }
  EXPECT_LE(end, 8u * 1024) << "fits the 8 KiB code RAM";
  for (const char* sym : {"_start", "lensvp_start", "lensvp_trap", "lensvp_trap_entry", "lensvp_fw_boot", "lensvp_fw",
                          "lensvp_boot_block", "lensvp_boot_result", "__global_pointer$", "__stack_top"})
    EXPECT_NE(img.find(sym), nullptr) << sym;
  EXPECT_EQ(img.find("lensvp_boot_block")->size, 44u);
  EXPECT_EQ(img.function_at(img.find("lensvp_fw_boot")->addr + 2), "lensvp_fw_boot");
  EXPECT_NO_THROW(img.check_fits(0, 8 * 1024));
  try {
    img.check_fits(0, 1024);
    FAIL() << "fits 1 KiB?";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("does not fit the RAM [0x00000000, 0x000003ff] (1 KiB)"), std::string::npos)
        << e.what();
  }
}

TEST_F(Rv32Elf, DamagedImagesAreRefusedWithWhatIsWrong) {
  EXPECT_NE(error_of("elf_short.elf", [](std::vector<char>& b) { b.resize(40); }).find("truncated"), std::string::npos);
  EXPECT_NE(error_of("elf_magic.elf", [](std::vector<char>& b) { b[1] = 'X'; }).find("not an ELF file"),
            std::string::npos);
  EXPECT_NE(error_of("elf_64.elf", [](std::vector<char>& b) { b[EI_CLASS] = ELFCLASS64; }).find("not a 32-bit"),
            std::string::npos);
  EXPECT_NE(error_of("elf_arm.elf",
                     [](std::vector<char>& b) {
                       const std::uint16_t arm = EM_ARM;
                       std::memcpy(&b[offsetof(Elf32_Ehdr, e_machine)], &arm, 2);
                     })
                .find("not RISC-V"),
            std::string::npos);
  EXPECT_NE(error_of("elf_fpu.elf",
                     [](std::vector<char>& b) {
                       std::uint32_t flags;
                       std::memcpy(&flags, &b[offsetof(Elf32_Ehdr, e_flags)], 4);
                       flags |= EF_RISCV_FLOAT_ABI_DOUBLE;
                       std::memcpy(&b[offsetof(Elf32_Ehdr, e_flags)], &flags, 4);
                     })
                .find("another ABI"),
            std::string::npos);
  EXPECT_NE(error_of("elf_rel.elf",
                     [](std::vector<char>& b) {
                       const std::uint16_t rel = ET_REL;
                       std::memcpy(&b[offsetof(Elf32_Ehdr, e_type)], &rel, 2);
                     })
                .find("not an executable"),
            std::string::npos);
  EXPECT_NE(error_of("elf_cut.elf", [](std::vector<char>& b) { b.resize(0x1100); }).find("truncated"),
            std::string::npos)
      << "the segment's bytes are cut off";
}

// Issue #28: an image with a second symbol table (a crafted one had 30,000, each over the same
// symbols: the reader took 29.5 s) is refused at once; an odd entry point is refused by the
// check against the RAM, before anything is executed.
TEST_F(Rv32Elf, ASecondSymbolTableAndAnOddEntryAreRefused) {
  const std::string two = error_of("elf_two_symtabs.elf", [](std::vector<char>& b) {
    Elf32_Ehdr eh;
    std::memcpy(&eh, b.data(), sizeof eh);
    int symtab = -1;
    for (int i = 0; i < eh.e_shnum; ++i) {
      Elf32_Shdr sh;
      std::memcpy(&sh, &b[eh.e_shoff + std::size_t(i) * sizeof sh], sizeof sh);
      if (sh.sh_type == SHT_SYMTAB) symtab = i;
    }
    ASSERT_GE(symtab, 0);
    const int other = symtab == 1 ? 2 : 1;  // another section's header becomes a copy of it
    std::memcpy(&b[eh.e_shoff + std::size_t(other) * sizeof(Elf32_Shdr)],
                &b[eh.e_shoff + std::size_t(symtab) * sizeof(Elf32_Shdr)], sizeof(Elf32_Shdr));
  });
  EXPECT_NE(two.find("more than one symbol table"), std::string::npos) << two;
  ElfImage img = ElfImage::read(LENSVP_FW_ELF);
  img.entry = 0x1;
  try {
    img.check_fits(0, 8 * 1024);
    ADD_FAILURE() << "an odd entry point was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("entry point 0x00000001 is odd"), std::string::npos) << e.what();
  }
}
