#include "resampler_core/fir_bank.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace lensvp::resampler {

const char* to_string(Window w) {
  switch (w) {
    case Window::lanczos: return "lanczos";
    case Window::hann: return "hann";
    case Window::blackman: return "blackman";
  }
  return "?";
}

Window window_from_string(const std::string& s) {
  if (s == "lanczos") return Window::lanczos;
  if (s == "hann") return Window::hann;
  if (s == "blackman") return Window::blackman;
  throw std::invalid_argument("window '" + s + "' is not lanczos, hann or blackman");
}

namespace {

double sinc(double x) {
  if (x == 0) return 1.0;
  const double px = M_PI * x;
  return std::sin(px) / px;
}

// The windowed sinc at x for half-width a.
double kernel(double x, double a, Window w) {
  if (std::abs(x) >= a) return 0.0;
  const double u = x / a;
  switch (w) {
    case Window::lanczos: return sinc(x) * sinc(u);
    case Window::hann: return sinc(x) * 0.5 * (1 + std::cos(M_PI * u));
    case Window::blackman: return sinc(x) * (0.42 + 0.5 * std::cos(M_PI * u) + 0.08 * std::cos(2 * M_PI * u));
  }
  return 0.0;
}

}  // namespace

FirBank make_fir_bank(int taps, int phases, Window w) {
  if (taps < 2 || taps > 16) throw std::invalid_argument("FIR taps " + std::to_string(taps) + " outside 2..16");
  if (phases < 2 || phases > 256)
    throw std::invalid_argument("FIR phases " + std::to_string(phases) + " outside 2..256");
  FirBank b;
  b.taps = taps;
  b.phases = phases;
  b.coeffs.assign(std::size_t(taps) * phases, 0);
  const double one = double(1 << b.frac_bits), a = taps / 2.0;
  for (int p = 0; 2 * p <= phases; ++p) {
    const double t = double(p) / phases;
    std::vector<double> h(static_cast<std::size_t>(taps));
    for (int k = 0; k < taps; ++k) h[k] = kernel(b.first_tap(p) + k - t, a, w);
    const double sum = std::accumulate(h.begin(), h.end(), 0.0);
    std::vector<std::int32_t> q(static_cast<std::size_t>(taps));
    std::vector<double> loss(static_cast<std::size_t>(taps));  // what rounding took away, in LSBs
    for (int k = 0; k < taps; ++k) {
      const double v = h[k] / sum * one;
      q[k] = std::int32_t(std::lround(v));
      loss[k] = v - q[k];
    }
    int residue = (1 << b.frac_bits) - std::accumulate(q.begin(), q.end(), 0);
    // Self-symmetric phases (t = 0 and t = 1/2) must stay symmetric: their residue goes to the
    // centre tap (t = 0, odd taps), or half to each of the two centre taps (sums of mirrored
    // pairs are even).
    const int centre = -b.first_tap(p);  // tap index at offset 0 from the integer part
    if (p == 0) {
      // t = 0: symmetric about the centre tap (an even bank's last tap sits at x = a: zero).
      q[centre] += residue;
      residue = 0;
    } else if (2 * p == phases) {
      // t = 1/2: symmetric about the midpoint of taps centre and centre + 1; the mirrored
      // pairs make the sum, and so the residue, even.
      if (residue % 2 != 0) throw std::logic_error("odd rounding residue in the half-sample phase");
      q[centre] += residue / 2;
      q[centre + 1] += residue / 2;
      residue = 0;
    }
    // Otherwise: largest remainder, ties to the lower tap.
    while (residue != 0) {
      const int dir = residue > 0 ? 1 : -1;
      int best = 0;
      for (int k = 1; k < taps; ++k)
        if (loss[k] * dir > loss[best] * dir) best = k;
      q[best] += dir;
      loss[best] -= dir;
      residue -= dir;
    }
    std::copy(q.begin(), q.end(), b.coeffs.begin() + std::ptrdiff_t(p) * taps);
    // Phase P - p is phase p mirrored (windows placed by first_tap make this exact).
    if (p > 0 && 2 * p < phases)
      std::reverse_copy(q.begin(), q.end(), b.coeffs.begin() + std::ptrdiff_t(phases - p) * taps);
  }
  check_bank(b);
  return b;
}

void check_bank(const FirBank& b) {
  if (b.taps < 1 || b.taps > 16 || b.phases < 1 || b.phases > 256 || b.frac_bits < 1 || b.frac_bits > 15 ||
      b.coeffs.size() != std::size_t(b.taps) * std::size_t(b.phases))
    throw std::invalid_argument("FIR bank: " + std::to_string(b.phases) + " phases x " + std::to_string(b.taps) +
                                " taps with " + std::to_string(b.coeffs.size()) + " coefficients, Q1." +
                                std::to_string(b.frac_bits) + " (allowed 1..256 phases, 1..16 taps, Q1.1..Q1.15)");
  // The vertical and horizontal accumulators are 32-bit signed: sum(|c|)·65535 must fit.
  for (int p = 0; p < b.phases; ++p) {
    std::int64_t pos = 0, neg = 0;
    for (int k = 0; k < b.taps; ++k) (b.phase(p)[k] > 0 ? pos : neg) += b.phase(p)[k];
    if (pos * 65535 + (1 << (b.frac_bits - 1)) > INT32_MAX || neg * 65535 < INT32_MIN)
      throw std::invalid_argument("FIR phase " + std::to_string(p) + " would overflow the 32-bit accumulator");
  }
}

}  // namespace lensvp::resampler
