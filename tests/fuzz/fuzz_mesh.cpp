// libFuzzer: the mesh file reader (resampler::read_mesh).
#include "fuzz_common.h"
#include "resampler_core/mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = lensvp::fuzz::as_file(data, size, ".mesh");
  lensvp::fuzz::expect_accept_or_one_line([&] { lensvp::resampler::read_mesh(path); });
  return 0;
}
