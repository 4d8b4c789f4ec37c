// Grey from BGR, as a grey (one-channel) datapath takes a colour camera's pixels: ITU-R BT.601
// luma weights in 8-bit fixed point (77 R + 150 G + 29 B, rounded).  Plain C++: the grey
// resampling unit and the run's quality reference use the same arithmetic.
#pragma once

#include <cstdint>

namespace lensvp::models {

inline std::uint8_t bt601_luma(std::uint8_t b, std::uint8_t g, std::uint8_t r) {
  return std::uint8_t((29u * b + 150u * g + 77u * r + 128u) >> 8);
}

}  // namespace lensvp::models
