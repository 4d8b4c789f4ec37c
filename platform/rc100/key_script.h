// The keyboard's script file (--keys): "time_ms key" lines, '#' starts a comment.  Plain C++
// (no SystemC): the key-script fuzzer (tests/fuzz/) links it alone.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace lensvp::platform {

struct KeyEvent {
  double time_ms;
  char key;
};

// Parses a key script; throws std::invalid_argument naming the file and line on a bad line.
// A key script larger than this (or with a line over 4096 characters) is refused.
constexpr std::size_t kMaxKeyScriptBytes = 1 << 20;
std::vector<KeyEvent> read_key_script(const std::string& path);

}  // namespace lensvp::platform
