// The host's cache only, nothing modelled: a line, burst or row about to be copied has its
// cache lines asked for from memory while the current one is worked on (frames and banks are
// gone through in order, and a 720p frame does not stay in a 1 MB L2 between frames).
#pragma once

#include <cstddef>
#include <cstdint>

#include "hwy/cache_control.h"

namespace lensvp::models {

inline void prefetch_bytes(const std::uint8_t* p, std::size_t n) {
  for (std::size_t a = 0; a < n; a += 64) hwy::Prefetch(p + a);  // (one a 64-byte cache line)
}

}  // namespace lensvp::models
