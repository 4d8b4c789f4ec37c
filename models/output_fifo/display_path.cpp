#include "output_fifo/display_path.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lensvp::models {

int clock_multiple(double core_mhz, double pixel_mhz) {
  if (!(core_mhz > 0) || !(pixel_mhz > 0)) return 0;
  const double r = core_mhz / pixel_mhz, n = std::round(r);
  return n >= 1 && std::fabs(r - n) <= 1e-9 * n ? int(n) : 0;
}

DisplayPath display_path(double core_mhz, double pixel_mhz, int fifo_depth, const std::string& unit) {
  DisplayPath p;
  p.fifo_depth = fifo_depth;
  if (fifo_depth < 0) throw std::invalid_argument("--output-fifo must be >= 0 pixels");
  if (fifo_depth > 0) return p;
  p.clocks_per_pixel = clock_multiple(core_mhz, pixel_mhz);
  if (p.clocks_per_pixel == 0) {
    std::ostringstream m;
    m << "core clock " << core_mhz << " MHz is not a whole multiple of the " << pixel_mhz
      << " MHz pixel clock, and without an output FIFO the " << unit
      << " drives the display in lock-step (N core clocks a pixel): give --clock-mhz N*" << pixel_mhz
      << ", or --output-fifo DEPTH to decouple the clocks";
    throw std::invalid_argument(m.str());
  }
  return p;
}

double lowest_clock_mhz(const std::function<bool(double)>& keeps_up, double lo, double hi, double rel_tol) {
  if (!keeps_up(hi)) return 0;
  if (keeps_up(lo)) return lo;
  while (hi - lo > rel_tol * hi) {
    const double mid = 0.5 * (lo + hi);
    (keeps_up(mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace lensvp::models
