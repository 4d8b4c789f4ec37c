// libFuzzer: the keyboard script reader (platform::read_key_script).
#include "fuzz_common.h"
#include "rc100/key_script.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lensvp::fuzz::as_file(data, size, ".keys");
  lensvp::fuzz::expect_accept_or_one_line([&] { lensvp::platform::read_key_script(path); });
  return 0;
}
