// Hex as a register, an address or a pc is written in messages and --stats: "0x" and at least
// 8 digits (a 32-bit word; more when the value needs them), e.g. 0x00001f80.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace lensvp::models {

inline std::string hex32(std::uint64_t v) {
  char s[24];
  std::snprintf(s, sizeof s, "0x%08llx", static_cast<unsigned long long>(v));
  return s;
}

}  // namespace lensvp::models
