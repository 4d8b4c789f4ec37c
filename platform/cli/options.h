// Option values shared by the sub-commands (parsed from text, with clear errors).
#pragma once

#include <string>
#include <utility>

#include "cli/commands.h"

namespace lensvp::cli {

// "X,Y" in pixels.
inline std::pair<double, double> parse_centre(const std::string& text) {
  const auto comma = text.find(',');
  try {
    if (comma == std::string::npos) throw std::invalid_argument("no comma");
    std::size_t used = 0;
    const double x = std::stod(text.substr(0, comma), &used);
    if (used != comma) throw std::invalid_argument("junk");
    const std::string rest = text.substr(comma + 1);
    const double y = std::stod(rest, &used);
    if (used != rest.size()) throw std::invalid_argument("junk");
    return {x, y};
  } catch (const std::exception&) {
    throw UsageError("--centre '" + text + "' is not X,Y in pixels (e.g. --centre 319.5,239.5)");
  }
}

}  // namespace lensvp::cli
