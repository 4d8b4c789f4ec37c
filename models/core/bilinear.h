// The one fixed-point bilinear arithmetic every interpolator uses (paper eq. 7 / 2004 eq. 3).
#pragma once

#include <algorithm>
#include <cstdint>

namespace lensvp::core {

// Integer and fraction of a Q.F coordinate.
struct Split {
  std::int32_t i;  // integer part (floor)
  std::int32_t f;  // fraction, Q0.F
};
inline Split split(std::int32_t q, int frac_bits) {
  return {q >> frac_bits, q & ((1 << frac_bits) - 1)};
}

// A..D are the neighbourhood (A top-left, B top-right, C bottom-left, D bottom-right).
// Corners estimated by the planar patch may lie outside 0..255, hence int.
//   top = A(1-xf) + B xf, bottom = C(1-xf) + D xf        Q.F
//   v   = top(1-yf) + bottom yf                          Q.2F
//   out = (v + 2^(2F-1)) >> 2F, clamped to 0..255        round half up
// With C = A + D - B this equals the 2004 paper's three-point formula
// (1-xf)A + (xf-yf)B + yf D exactly (a polynomial identity), so the three-point path needs
// no arithmetic of its own.
// Computed as top = A·2^F + (B - A)·xf, v = top·2^F + (bottom - top)·yf: the same integers
// with three multiplies instead of six.  With corners in -255..510 (an estimate of 8-bit
// pixels) and F <= 10 every intermediate stays inside 32 bits.
inline int bilinear_q2f(int a, int b, int c, int d, int xf, int yf, int frac_bits) {
  const int one = 1 << frac_bits;
  const int top = a * one + (b - a) * xf;
  const int bottom = c * one + (d - c) * xf;
  return top * one + (bottom - top) * yf;
}
inline std::uint8_t bilinear(int a, int b, int c, int d, int xf, int yf, int frac_bits) {
  const int v = bilinear_q2f(a, b, c, d, xf, yf, frac_bits);
  const int out = (v + (1 << (2 * frac_bits - 1))) >> (2 * frac_bits);
  return static_cast<std::uint8_t>(std::clamp(out, 0, 255));
}
// All four corners genuine pixels (0..255): v is a convex combination, so the rounded
// result is 0..255 and needs no clamp.
inline std::uint8_t bilinear_genuine(int a, int b, int c, int d, int xf, int yf, int frac_bits) {
  const int v = bilinear_q2f(a, b, c, d, xf, yf, frac_bits);
  return static_cast<std::uint8_t>((v + (1 << (2 * frac_bits - 1))) >> (2 * frac_bits));
}

// Planar-patch estimate of the one missing corner from the other three (2004 eq. 4 and
// its mirrors): a corner equals the sum of its two edge-neighbours minus the opposite one.
enum Corner { kA = 0, kB = 1, kC = 2, kD = 3 };
inline int planar_estimate(int missing, const int v[4]) {
  switch (missing) {
    case kA: return v[kB] + v[kC] - v[kD];
    case kB: return v[kA] + v[kD] - v[kC];
    case kC: return v[kA] + v[kD] - v[kB];
    default: return v[kB] + v[kC] - v[kA];
  }
}

}  // namespace lensvp::core
