// Option values shared by the sub-commands (parsed from text, with clear errors).
#pragma once

#include <string>
#include <utility>

#include "cli/checked_options.h"
#include "cli/commands.h"

namespace lensvp::cli {

// "X,Y" in pixels, finite, inside a width x height image (0..width-1, 0..height-1).
inline std::pair<double, double> parse_centre(const std::string& text, int width, int height) {
  const auto comma = text.find(',');
  double x = 0, y = 0;
  if (comma == std::string::npos || !parse_finite(text.substr(0, comma), x) || !parse_finite(text.substr(comma + 1), y))
    throw UsageError("--centre '" + text + "' is not X,Y in pixels (two finite numbers, e.g. --centre 319.5,239.5)");
  if (x < 0 || y < 0 || x > width - 1 || y > height - 1)
    throw UsageError("--centre '" + text + "' is outside the " + std::to_string(width) + "x" + std::to_string(height) +
                     " image (allowed X 0.." + std::to_string(width - 1) + ", Y 0.." + std::to_string(height - 1) + ")");
  return {x, y};
}

}  // namespace lensvp::cli
