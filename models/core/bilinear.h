// The one fixed-point bilinear arithmetic every interpolator uses (paper eq. 7 / 2004 eq. 3).
#pragma once

#include <algorithm>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

// C channels (C <= 4) of genuine pixels at once: each corner is a word holding channel ch
// in bits 8ch..8ch+7; writes the C output bytes.  With SSE2 (every x86-64)
// and C > 1 all channels go through the same integer steps in vector lanes, exactly:
//   top, bottom = pmaddwd of the (A, B) and (C, D) byte pairs with (2^F - xf, xf)
//   v = top (2^F - yf) + bottom yf, as pmaddwd of 15-bit halves (top < 2^18 for F <= 10)
// (SSE2 itself, not Highway as four_point_row is: this is one pixel inline in the machine's
// loop, where a dispatched call per pixel costs more than the lanes save, and Highway 1.0.3's
// static target on plain x86-64 is its one-lane scalar one.  Plain C++ here makes the RGB
// machine 25-30 % slower, bench_core interp_rgb_machine.)
template <int C>
inline void bilinear_genuine_px(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d, int xf, int yf,
                                int frac_bits, std::uint8_t* out) {
#if defined(__SSE2__)
  if constexpr (C > 1) {
    const int one = 1 << frac_bits;
    const __m128i zero = _mm_setzero_si128();
    const __m128i ab = _mm_unpacklo_epi8(_mm_cvtsi32_si128(int(a)), _mm_cvtsi32_si128(int(b)));
    const __m128i cd = _mm_unpacklo_epi8(_mm_cvtsi32_si128(int(c)), _mm_cvtsi32_si128(int(d)));
    const __m128i wx = _mm_set1_epi32(int(unsigned(one - xf) | (unsigned(xf) << 16)));
    const __m128i wy = _mm_set1_epi32(int(unsigned(one - yf) | (unsigned(yf) << 16)));
    const __m128i top = _mm_madd_epi16(_mm_unpacklo_epi8(ab, zero), wx);
    const __m128i bottom = _mm_madd_epi16(_mm_unpacklo_epi8(cd, zero), wx);
    const __m128i low15 = _mm_set1_epi32(0x7FFF);
    const __m128i lo = _mm_or_si128(_mm_and_si128(top, low15), _mm_slli_epi32(_mm_and_si128(bottom, low15), 16));
    const __m128i hi = _mm_or_si128(_mm_srli_epi32(top, 15), _mm_slli_epi32(_mm_srli_epi32(bottom, 15), 16));
    __m128i v = _mm_add_epi32(_mm_slli_epi32(_mm_madd_epi16(hi, wy), 15), _mm_madd_epi16(lo, wy));
    v = _mm_add_epi32(v, _mm_set1_epi32(1 << (2 * frac_bits - 1)));
    v = _mm_srl_epi32(v, _mm_cvtsi32_si128(2 * frac_bits));
    v = _mm_packs_epi32(v, v);
    const std::uint32_t px = std::uint32_t(_mm_cvtsi128_si32(_mm_packus_epi16(v, v)));
    for (int ch = 0; ch < C; ++ch) out[ch] = std::uint8_t(px >> (8 * ch));
    return;
  }
#endif
  for (int ch = 0; ch < C; ++ch) {
    const int s = 8 * ch;
    out[ch] = bilinear_genuine(int((a >> s) & 0xFF), int((b >> s) & 0xFF), int((c >> s) & 0xFF), int((d >> s) & 0xFF), xf,
                               yf, frac_bits);
  }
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
