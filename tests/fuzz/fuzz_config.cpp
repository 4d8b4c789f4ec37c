// libFuzzer: the configuration file reader (calib::read_config).
#include "calib/config_file.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lensvp::fuzz::as_file(data, size, ".json");
  lensvp::fuzz::expect_accept_or_one_line([&] { lensvp::calib::read_config(path); });
  return 0;
}
