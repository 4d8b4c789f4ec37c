// What the word-wide register targets on a CPU's bus share (the CLINT, the test finisher, the
// watchdog): the one access they take - 32 bits, aligned, no byte enables - and its bytes,
// little endian as the bus carries them.
#pragma once

#include <cstdint>

#include <tlm>

namespace lensvp::models {

// true for a 4-byte access at a 4-aligned offset without byte enables; else sets
// TLM_BURST_ERROR_RESPONSE and returns false.
inline bool word_access(tlm::tlm_generic_payload& t) {
  if (t.get_data_length() == 4 && t.get_address() % 4 == 0 && !t.get_byte_enable_ptr() && t.get_streaming_width() == 4)
    return true;
  t.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
  return false;
}
inline std::uint32_t get_word(const unsigned char* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}
inline void put_word(unsigned char* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}

}  // namespace lensvp::models
