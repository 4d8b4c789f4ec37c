#include "interp_cache/unit_schedule.h"

#include "common/on_time.h"
#include "output_fifo/display_path.h"

namespace lensvp::models {

void FrameDemand::clear() {
  prime_start_ps = 0;
  prime_cycles = 0;
  lines.clear();
  go.clear();
}

std::uint64_t FrameDemand::fingerprint() const {
  // FNV-1a over the numbers a replay reads.
  std::uint64_t h = 1469598103934665603ull;
  const auto mix = [&h](std::uint64_t v) {
    for (int i = 0; i < 8; ++i, v >>= 8) h = (h ^ (v & 0xFF)) * 1099511628211ull;
  };
  mix(std::uint64_t(prime_start_ps * 1e3));
  mix(prime_cycles);
  mix(lines.size());
  for (const LineDemand& l : lines) {
    mix(l.lead), mix(l.step), mix(l.cycles), mix(l.go >= 0);
    if (l.go >= 0)
      for (int p = 0; p < width; ++p) mix(go[std::size_t(l.go) + std::size_t(p)]);
  }
  return h;
}

std::uint64_t late_pixels_through_fifo(const FrameDemand& d, double clock_mhz, int depth, const DisplayRaster& raster,
                                       double frame_ps) {
  const double t = 1e6 / clock_mhz;
  FifoTiming fifo(depth, t, raster);
  fifo.begin_frame();
  std::vector<double> exit(std::size_t(d.width)), ready(std::size_t(d.width));
  const int out = FrameDemand::kInterpStages + 1;
  double free = d.prime_start_ps + t * double(FrameDemand::kPipelineClocks + d.prime_cycles);
  std::uint64_t late = 0;
  for (std::size_t y = 0; y < d.lines.size(); ++y) {
    if (free >= frame_ps) {  // reset by the next vsync: the rest of the frame is never made
      late += std::uint64_t(d.lines.size() - y) * std::uint64_t(d.width);
      break;
    }
    const LineDemand& l = d.lines[y];
    for (int p = 0; p < d.width; ++p) exit[std::size_t(p)] = free + t * double(d.go_clock(l, p) + out);
    const double hold = fifo.push_line(int(y), exit.data(), d.width, ready.data());
    const double row_ps = raster.row0_ps + double(y) * raster.line_ps;
    for (int p = 0; p < d.width; ++p)
      late += ready[std::size_t(p)] > row_ps + double(p) * raster.pixel_ps + kOnTimeTolerancePs;
    free += t * double(l.cycles) + hold;
  }
  return late;
}

}  // namespace lensvp::models
