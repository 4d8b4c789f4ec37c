// What every libFuzzer target of lensvp checks: the reader given arbitrary bytes (as a file)
// either accepts them or refuses them with std::invalid_argument carrying one line; any
// other exception, a crash, a sanitizer report or a hang is a finding.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace lensvp::fuzz {

// The input as a file (the readers take paths), named with `ext`.
inline std::string as_file(const std::uint8_t* data, std::size_t size, const char* ext) {
  static const std::string path = "/tmp/lensvp_fuzz_" + std::to_string(::getpid()) + ext;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

template <class Read>
void expect_accept_or_one_line(Read read) {
  try {
    read();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (what.empty() || what.find('\n') != std::string::npos) {
      std::fprintf(stderr, "refusal is not one line: '%s'\n", what.c_str());
      std::abort();
    }
  }
  // anything else escapes: libFuzzer reports it (uncaught exception -> abort)
}

}  // namespace lensvp::fuzz
