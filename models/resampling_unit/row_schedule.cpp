#include "resampling_unit/row_schedule.h"

#include <algorithm>

#include "common/on_time.h"

namespace lensvp::models {

std::uint64_t late_pixels_through_fifo(const RowWork& w, double clock_mhz, int depth, const DisplayRaster& raster,
                                       double frame_ps) {
  const double t = 1e6 / clock_mhz;
  FifoTiming fifo(depth, t, raster);
  fifo.begin_frame();
  std::vector<double> exit(std::size_t(w.width)), ready(std::size_t(w.width));
  const double fill_ps = t * double(w.width + 1), row_ps = t * double(w.width) * w.ii;
  double unit_free = 0, fill_free = 0, filled = 0;
  int next_row = 0, prev_first = 0;
  std::uint64_t late = 0;
  const int h = int(w.input_rows.size());
  for (int y = 0; y < h; ++y) {
    if (unit_free >= frame_ps) {
      late += std::uint64_t(h - y) * std::uint64_t(w.width);
      break;
    }
    const auto [first, last] = w.input_rows[std::size_t(y)];
    for (; next_row <= last; ++next_row) {
      const int overwritten = next_row - w.buffer_lines;
      const bool in_use = overwritten >= 0 && overwritten >= prev_first;
      fill_free = filled = (in_use ? std::max(fill_free, unit_free) : fill_free) + fill_ps;
    }
    const double start = std::max(unit_free, filled);
    for (int x = 0; x < w.width; ++x) exit[std::size_t(x)] = start + t * double(w.latency + x * w.ii);
    const double hold = fifo.push_line(y, exit.data(), w.width, ready.data());
    const double shown0 = raster.row0_ps + double(y) * raster.line_ps;
    for (int x = 0; x < w.width; ++x) late += ready[std::size_t(x)] > shown0 + double(x) * raster.pixel_ps + kOnTimeTolerancePs;
    unit_free = start + row_ps + hold;
    prev_first = first;
  }
  return late;
}

}  // namespace lensvp::models
