#include "interp_cache/unit_schedule.h"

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
  FifoReplay replay(depth, t, raster);
  const int out = FrameDemand::kInterpStages + 1;
  double free = d.prime_start_ps + t * double(FrameDemand::kPipelineClocks + d.prime_cycles);
  for (std::size_t y = 0; y < d.lines.size(); ++y) {
    if (free >= frame_ps) {  // reset by the next vsync: the rest of the frame is never made
      replay.drop_rows(int(y));
      break;
    }
    const LineDemand& l = d.lines[y];
    double* exit = replay.exits();
    for (int p = 0; p < d.width; ++p) exit[p] = free + t * double(d.go_clock(l, p) + out);
    free += t * double(l.cycles) + replay.push_row(int(y));
  }
  return replay.late();
}

}  // namespace lensvp::models
