#include "mapping.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lensvp::core {

const char* to_string(Normalisation n) { return n == Normalisation::corner ? "corner" : "edge"; }

Normalisation normalisation_from_string(const std::string& s) {
  if (s == "corner") return Normalisation::corner;
  if (s == "edge") return Normalisation::edge;
  throw std::invalid_argument("normalisation '" + s + "' is not one of: corner, edge");
}

std::uint64_t norm_radius2_q2(int width, int height, Normalisation n) {
  const std::uint64_t w = static_cast<std::uint64_t>(width), h = static_cast<std::uint64_t>(height);
  return n == Normalisation::corner ? w * w + h * h : w * w;
}

namespace {

std::int32_t half_pixels(double v) { return static_cast<std::int32_t>(std::lround(2.0 * v)); }

// s = k·r_u² in Q0.16 for a position relative to the centre (Q.1), stages 2 and 3.
inline std::uint64_t kr2_q16(const PipelineParams& p, std::uint64_t r2q) {
  const std::uint64_t r2n = (r2q * p.norm) >> p.norm_shift;
  return (r2n * p.k_q16) >> 16;
}

}  // namespace

std::uint64_t PipelineParams::max_kr2_q16() const {
  std::uint64_t worst = 0;
  for (int corner = 0; corner < 4; ++corner) {
    const std::int64_t xu = 2 * std::int64_t(corner & 1 ? width - 1 : 0) - cx2;
    const std::int64_t yu = 2 * std::int64_t(corner & 2 ? height - 1 : 0) - cy2;
    worst = std::max(worst, kr2_q16(*this, std::uint64_t(xu * xu + yu * yu)));
  }
  return worst;
}

PipelineParams make_pipeline_params(const CorrectionConfig& cfg) {
  std::ostringstream err;
  if (cfg.width < 2 || cfg.height < 2 || cfg.width > kMaxDimension || cfg.height > kMaxDimension) {
    err << "image size " << cfg.width << "x" << cfg.height << " is not supported (each side 2.."
        << kMaxDimension << ")";
    throw std::invalid_argument(err.str());
  }
  if (cfg.frac_bits < 1 || cfg.frac_bits > 10) {
    err << "coordinate fraction bits " << cfg.frac_bits << " out of range 1..10";
    throw std::invalid_argument(err.str());
  }
  if (!std::isfinite(cfg.k) || cfg.k < 0) {
    err << "k = " << cfg.k << " is not supported: the LUT holds the barrel branch, k >= 0";
    throw RangeError(err.str());
  }
  if (cfg.k >= 65536.0) {  // the K register is Q16.16: a larger k would wrap round
    err << "k = " << cfg.k << " does not fit the K register (unsigned Q16.16, k < 65536)";
    throw RangeError(err.str());
  }
  const double cx = cfg.cx(), cy = cfg.cy();
  if (!(cx >= 0 && cx <= cfg.width - 1 && cy >= 0 && cy <= cfg.height - 1)) {
    err << "centre (" << cx << "," << cy << ") is outside the image (x in 0.." << cfg.width - 1
        << ", y in 0.." << cfg.height - 1 << ")";
    throw std::invalid_argument(err.str());
  }

  PipelineParams p;
  p.width = cfg.width;
  p.height = cfg.height;
  p.frac_bits = cfg.frac_bits;
  p.cx2 = half_pixels(cx);
  p.cy2 = half_pixels(cy);
  p.k_q16 = static_cast<std::uint32_t>(std::lround(cfg.k * 65536.0));
  // norm = 2^(16+shift) / R2q with the largest shift that keeps norm in 32 bits.
  const std::uint64_t r2q = norm_radius2_q2(cfg.width, cfg.height, cfg.norm);
  int shift = 0;
  while (shift < 47 && ((std::uint64_t(1) << (16 + shift + 1)) / r2q) < (std::uint64_t(1) << 32)) ++shift;
  p.norm_shift = shift;
  p.norm = static_cast<std::uint32_t>(((std::uint64_t(1) << (16 + shift)) + r2q / 2) / r2q);

  const std::uint64_t worst = p.max_kr2_q16();
  if (worst >= kKR2One) {
    // The largest k that still fits, by the same arithmetic.
    PipelineParams q = p;
    std::uint32_t lo = 0, hi = p.k_q16;
    while (lo + 1 < hi) {
      q.k_q16 = lo + (hi - lo) / 2;
      (q.max_kr2_q16() < kKR2One ? lo : hi) = q.k_q16;
    }
    err << "k = " << cfg.k << " takes k*r_u^2 to " << worst / 65536.0 << " at an image corner ("
        << to_string(cfg.norm) << " normalisation, centre " << p.cx2 / 2.0 << "," << p.cy2 / 2.0
        << "); the magnification LUT covers [0, 1): k must be <= " << lo / 65536.0;
    throw RangeError(err.str());
  }
  return p;
}

void incremental_squares(std::int64_t a0, std::int64_t step, int n, std::int64_t* out) {
  std::int64_t a = a0, sq = a0 * a0;
  const std::int64_t step2 = step * step;
  for (int i = 0; i < n; ++i) {
    out[i] = sq;
    sq += 2 * step * a + step2;  // in hardware: a shifted with the step's bits appended
    a += step;
  }
}

void DistortionPipeline::scanline(int y, Coord* out) const {
  // Everything the loop needs, in locals: the coordinate stores could otherwise alias p_.
  const int F = p_.frac_bits, width = p_.width, cx2 = p_.cx2;
  const int shift = 18 - F;  // Q.1 × Q1.17 = Q.18 -> Q.F
  const int norm_shift = p_.norm_shift;
  const std::uint64_t norm = p_.norm, k = p_.k_q16;
  const std::uint16_t* const lut = lut_;
  const std::int64_t yu = 2 * std::int64_t(y) - p_.cy2;
  const std::int64_t cxF = std::int64_t(cx2) << (F - 1);
  const std::int64_t cyF = std::int64_t(p_.cy2) << (F - 1);
  const std::int64_t xmax = std::int64_t(width - 1) << F;
  const std::int64_t ymax = std::int64_t(p_.height - 1) << F;
  // M depends on x_u² only, and y_d on M only: pixel x and its mirror about the centre,
  // cx2 - x (x_u2 = ±a), share both.  So the line is walked outward from the centre,
  // a = |x_u2| = a0, a0 + 2, ..., with one M for the pair.  Stage 2's product r2q·norm
  // is stepped like stage 1's square: r2q grows by 4a + 4 from one a to the next, and
  // that step by 8 (the same integers, mod 2^64, as the multiply).
  std::int64_t a = cx2 & 1;                   // the pixel(s) nearest the centre
  int xr = (cx2 + 1) / 2, xl = cx2 / 2;       // x_u2 = a and -a
  std::uint64_t prod = (std::uint64_t(a * a) + std::uint64_t(yu * yu)) * norm;
  std::uint64_t step = std::uint64_t(4 * a + 4) * norm;
  const std::uint64_t step2 = 8 * norm;
  for (;; a += 2, ++xr, --xl) {
    const bool right = xr < width, left = xl >= 0;
    if (!right && !left) break;
    const std::uint64_t s = ((prod >> norm_shift) * k) >> 16;  // stages 2 and 3
    prod += step;
    step += step2;
    // Configuration was validated (max over corners < 1), so s < 1 here.
    const std::int64_t m = MagnificationLut::interpolate(lut, static_cast<KR2Q16>(s));
    const std::int64_t xm = a * m;
    const auto yd = static_cast<std::int32_t>(std::clamp<std::int64_t>(cyF + ((yu * m) >> shift), 0, ymax));
    if (right) out[xr] = {static_cast<std::int32_t>(std::clamp<std::int64_t>(cxF + (xm >> shift), 0, xmax)), yd};
    if (left && xl != xr)
      out[xl] = {static_cast<std::int32_t>(std::clamp<std::int64_t>(cxF + ((-xm) >> shift), 0, xmax)), yd};
  }
}

std::vector<Coord> DistortionPipeline::frame() const {
  std::vector<Coord> coords(std::size_t(p_.width) * std::size_t(p_.height));
  for (int y = 0; y < p_.height; ++y) scanline(y, coords.data() + std::size_t(y) * std::size_t(p_.width));
  return coords;
}

void float_mapping(const CorrectionConfig& cfg, std::vector<float>& map_x, std::vector<float>& map_y) {
  const PipelineParams p = make_pipeline_params(cfg);  // validates; same (rounded) centre
  const double cx = p.cx2 / 2.0, cy = p.cy2 / 2.0;
  const double r2 = norm_radius2_q2(cfg.width, cfg.height, cfg.norm) / 4.0;
  map_x.resize(std::size_t(cfg.width) * std::size_t(cfg.height));
  map_y.resize(map_x.size());
  for (int y = 0; y < cfg.height; ++y)
    for (int x = 0; x < cfg.width; ++x) {
      const double xu = x - cx, yu = y - cy;
      const double m = magnification_exact(cfg.k * (xu * xu + yu * yu) / r2);
      const std::size_t i = std::size_t(y) * std::size_t(cfg.width) + std::size_t(x);
      map_x[i] = static_cast<float>(cx + xu * m);
      map_y[i] = static_cast<float>(cy + yu * m);
    }
}

}  // namespace lensvp::core
