#include "rc100/key_script.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "fileio/safe_file.h"

namespace lensvp::platform {

std::vector<KeyEvent> read_key_script(const std::string& path) {
  fileio::LineReader in(path, "key script", kMaxKeyScriptBytes);
  std::vector<KeyEvent> ev;
  std::string line;
  while (in.next(line)) {
    const int n = in.line_no();
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream ls(line);
    double t;
    std::string key, extra;
    if (!(ls >> t)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank
      throw std::invalid_argument(path + ":" + std::to_string(n) + ": expected 'time_ms key'");
    }
    if (!(ls >> key) || key.size() != 1 || (ls >> extra) || !(t >= 0) || !std::isfinite(t))
      throw std::invalid_argument(path + ":" + std::to_string(n) + ": expected 'time_ms key' (time >= 0, one character)");
    ev.push_back({t, key[0]});
  }
  std::stable_sort(ev.begin(), ev.end(), [](const KeyEvent& a, const KeyEvent& b) { return a.time_ms < b.time_ms; });
  return ev;
}

}  // namespace lensvp::platform
