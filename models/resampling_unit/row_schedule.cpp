#include "resampling_unit/row_schedule.h"

#include <algorithm>

namespace lensvp::models {

std::uint64_t late_pixels_through_fifo(const RowWork& w, double clock_mhz, int depth, const DisplayRaster& raster,
                                       double frame_ps) {
  const double t = 1e6 / clock_mhz;
  FifoReplay replay(depth, t, raster);
  const double fill_ps = t * double(w.width + 1), row_ps = t * double(w.width) * w.ii;
  double unit_free = 0, fill_free = 0, filled = 0;
  int next_row = 0, prev_first = 0;
  for (int y = 0; y < int(w.input_rows.size()); ++y) {
    if (unit_free >= frame_ps) {  // reset by the next vsync: the rest of the frame is never made
      replay.drop_rows(y);
      break;
    }
    const auto [first, last] = w.input_rows[std::size_t(y)];
    for (; next_row <= last; ++next_row) {
      const int overwritten = next_row - w.buffer_lines;
      const bool in_use = overwritten >= 0 && overwritten >= prev_first;
      fill_free = filled = (in_use ? std::max(fill_free, unit_free) : fill_free) + fill_ps;
    }
    const double start = std::max(unit_free, filled);
    double* exit = replay.exits();
    for (int x = 0; x < w.width; ++x) exit[x] = start + t * double(w.latency + x * w.ii);
    unit_free = start + row_ps + replay.push_row(y);
    prev_first = first;
  }
  return replay.late();
}

}  // namespace lensvp::models
