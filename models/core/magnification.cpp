#include "magnification.h"

#include <cmath>
#include <sstream>

namespace lensvp::core {

double magnification_exact(double s) {
  if (!(s > kConvergenceMin && s < kConvergenceMax)) {
    std::ostringstream msg;
    msg << "k*r_u^2 = " << s << " is outside the convergence range (-4/27, 4) of M = 1/(1 + k M^2 r_u^2)";
    throw RangeError(msg.str());
  }
  // Newton on g(M) = s M^3 + M - 1, started at 1 (the root is in (0, 1] for s >= 0 and in
  // [1, 1.5) for s in (-4/27, 0)); g is monotone there, so this converges quadratically.
  double m = 1.0;
  for (int i = 0; i < 100; ++i) {
    const double g = s * m * m * m + m - 1.0;
    const double dg = 3.0 * s * m * m + 1.0;
    const double step = g / dg;
    m -= step;
    if (std::fabs(step) < 1e-17) break;
  }
  return m;
}

std::uint16_t MagnificationLut::entry_for(double m) {
  const double word = std::nearbyint(m * double(1 << kMagFracBits)) - kImplicit;
  if (word < 0) return 0;
  if (word > 0xFFFF) return 0xFFFF;
  return static_cast<std::uint16_t>(word);
}

MagnificationLut::MagnificationLut() {
  for (int i = 0; i < kEntries; ++i)
    table_[static_cast<std::size_t>(i)] = entry_for(magnification_exact(i / double(kEntries)));
}

MagnificationLut::Accuracy MagnificationLut::accuracy() const {
  Accuracy acc{0.0, 0.0, 0};
  for (KR2Q16 s = 0; s < kKR2One; ++s) {
    const double approx = lookup(s) / double(1 << kMagFracBits);
    const double err = std::fabs(approx - magnification_exact(s / double(kKR2One)));
    if (err > acc.worst_abs_error) {
      acc.worst_abs_error = err;
      acc.worst_input = s;
    }
  }
  acc.bits = -std::log2(acc.worst_abs_error);
  return acc;
}

}  // namespace lensvp::core
