// The checksum of displayed frames, shared by the display models (VGA DAC, 720p sink) and
// the tests that compare them with the cores: FNV-1a 64 over the buffer's 64-bit
// little-endian words (a short tail zero-padded to a word) — a frame a millisecond faster
// than byte-wise, and as good a fingerprint for comparing frames.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace lensvp::models {

inline std::uint64_t fnv1a64(const std::uint8_t* data, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, data + i, 8);
    h = (h ^ w) * 0x100000001b3ull;
  }
  if (i < n) {
    std::uint64_t w = 0;
    std::memcpy(&w, data + i, n - i);
    h = (h ^ w) * 0x100000001b3ull;
  }
  return h;
}

}  // namespace lensvp::models
