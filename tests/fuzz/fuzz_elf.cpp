// libFuzzer: the rv32 ELF reader (rv32::ElfImage::read) and what the platform does with an
// image before it runs it: the check against the 8 KiB code RAM and the symbol look-ups (the
// boot block, the firmware's state, a pc's function).  Seeded with the image the build makes.
#include "fuzz_common.h"
#include "rv32_cpu/elf_image.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lensvp::fuzz::as_file(data, size, ".elf");
  lensvp::fuzz::expect_accept_or_one_line([&] {
    const lensvp::rv32::ElfImage img = lensvp::rv32::ElfImage::read(path);
    img.check_fits(0, 8 * 1024);
    for (const char* name : {"lensvp_boot_block", "lensvp_fw", "lensvp_boot_result", "__stack_top"})
      if (const auto* s = img.find(name)) (void)s->size;
    (void)img.function_at(img.entry);
  });
  return 0;
}
