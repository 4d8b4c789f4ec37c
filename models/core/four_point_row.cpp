#include "four_point_row.h"

#include <algorithm>
#include <cstring>

#include "bilinear.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define LENSVP_FOUR_POINT_AVX2 1
#endif

namespace lensvp::core {

namespace {

template <int C>
std::uint32_t load_px(const std::uint8_t* p) {
  std::uint32_t v = p[0];
  if constexpr (C > 1) v |= std::uint32_t(p[1]) << 8;
  if constexpr (C > 2) v |= std::uint32_t(p[2]) << 16;
  if constexpr (C > 3) v |= std::uint32_t(p[3]) << 24;
  return v;
}

bool same_coords(const Coord* a, const Coord* b, int n) {
  return n <= 0 || std::memcmp(a, b, std::size_t(n) * sizeof(Coord)) == 0;
}

// Pixels i0..i1-1 exactly as Interpolator::four_point_line blends them.
template <int C>
void scalar_span(const std::uint8_t* frame, int w, int h, int f, const Coord* q, int i0, int i1, std::uint8_t* out) {
  const int fmask = (1 << f) - 1, wmax = w - 1, hmax = h - 1;
  const std::size_t row = std::size_t(w) * C;
  for (int i = i0; i < i1; ++i) {
    const int xi = q[i].x >> f, yi = q[i].y >> f;
    const int x0 = std::clamp(xi, 0, wmax), x1 = std::clamp(xi + 1, 0, wmax);
    const int y0 = std::clamp(yi, 0, hmax), y1 = std::clamp(yi + 1, 0, hmax);
    const std::uint8_t* r0 = frame + std::size_t(y0) * row;
    const std::uint8_t* r1 = frame + std::size_t(y1) * row;
    bilinear_genuine_px<C>(load_px<C>(r0 + std::size_t(x0) * C), load_px<C>(r0 + std::size_t(x1) * C),
                           load_px<C>(r1 + std::size_t(x0) * C), load_px<C>(r1 + std::size_t(x1) * C),
                           q[i].x & fmask, q[i].y & fmask, f, out + std::size_t(i) * C);
  }
}

void scalar_row(const std::uint8_t* frame, int w, int h, int c, int f, const Coord* q, int n, std::uint8_t* out) {
  switch (c) {
    case 1: return scalar_span<1>(frame, w, h, f, q, 0, n, out);
    case 2: return scalar_span<2>(frame, w, h, f, q, 0, n, out);
    case 3: return scalar_span<3>(frame, w, h, f, q, 0, n, out);
    default: return scalar_span<4>(frame, w, h, f, q, 0, n, out);
  }
}

#if LENSVP_FOUR_POINT_AVX2

inline long long load64(const std::uint8_t* p) {
  long long v;
  std::memcpy(&v, p, 8);
  return v;
}

// Eight coordinates split: integer parts clamped (x0, y0), fractions, and whether all eight
// neighbourhoods are inside the image (x0 + 1 <= W-1 and y0 + 1 <= H-1, so x1 = x0 + 1 and
// y1 = y0 + 1: no clamping changes a corner).
struct Lanes {
  __m256i x0, y0, xf, yf;
  bool inside;
};

__attribute__((target("avx2"))) inline Lanes split8(const Coord* q, const Coord* expect, __m256i& diff,
                                                    __m128i fcount, __m256i fmask, __m256i wlim, __m256i hlim) {
  const __m256i lo = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(q));
  const __m256i hi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(q + 4));
  if (expect) {
    const __m256i elo = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(expect));
    const __m256i ehi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(expect + 4));
    diff = _mm256_or_si256(diff, _mm256_or_si256(_mm256_xor_si256(lo, elo), _mm256_xor_si256(hi, ehi)));
  }
  const __m256i even_odd = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
  const __m256i a = _mm256_permutevar8x32_epi32(lo, even_odd);  // x0..x3 | y0..y3
  const __m256i b = _mm256_permutevar8x32_epi32(hi, even_odd);  // x4..x7 | y4..y7
  const __m256i x = _mm256_permute2x128_si256(a, b, 0x20);
  const __m256i y = _mm256_permute2x128_si256(a, b, 0x31);
  Lanes l;
  const __m256i xi = _mm256_sra_epi32(x, fcount), yi = _mm256_sra_epi32(y, fcount);
  l.xf = _mm256_and_si256(x, fmask);
  l.yf = _mm256_and_si256(y, fmask);
  const __m256i zero = _mm256_setzero_si256();
  // Inside: 0 <= xi < W-1 and 0 <= yi < H-1 (then clamping is the identity on all four).
  const __m256i out_x = _mm256_or_si256(_mm256_cmpgt_epi32(zero, xi), _mm256_cmpgt_epi32(xi, wlim));
  const __m256i out_y = _mm256_or_si256(_mm256_cmpgt_epi32(zero, yi), _mm256_cmpgt_epi32(yi, hlim));
  l.inside = _mm256_testz_si256(_mm256_or_si256(out_x, out_y), _mm256_or_si256(out_x, out_y));
  l.x0 = xi;
  l.y0 = yi;
  return l;
}

// Per lane (one pixel a 32-bit lane): top = A(2^F - xf) + B xf from a word holding A in bits
// 0..15 and B in 16..31 (pmaddwd), then v = top (2^F - yf) + bottom yf, rounded, >> 2F.
__attribute__((target("avx2"))) inline __m256i blend8(__m256i ab, __m256i cd, __m256i xf, __m256i yf, __m256i one,
                                                      __m256i half, __m128i f2count) {
  const __m256i wx = _mm256_or_si256(_mm256_sub_epi32(one, xf), _mm256_slli_epi32(xf, 16));
  const __m256i top = _mm256_madd_epi16(ab, wx);
  const __m256i bottom = _mm256_madd_epi16(cd, wx);
  const __m256i v = _mm256_add_epi32(_mm256_mullo_epi32(top, _mm256_sub_epi32(one, yf)), _mm256_mullo_epi32(bottom, yf));
  return _mm256_srl_epi32(_mm256_add_epi32(v, half), f2count);
}

__attribute__((target("avx2"))) bool avx2_row_c1(const std::uint8_t* frame, int w, int h, int f, const Coord* q, int n,
                                                 std::uint8_t* out, const Coord* expect) {
  __m256i diff = _mm256_setzero_si256();
  const __m128i fcount = _mm_cvtsi32_si128(f), f2count = _mm_cvtsi32_si128(2 * f);
  const __m256i fmask = _mm256_set1_epi32((1 << f) - 1), one = _mm256_set1_epi32(1 << f);
  const __m256i half = _mm256_set1_epi32(1 << (2 * f - 1));
  const __m256i wlim = _mm256_set1_epi32(w - 2), hlim = _mm256_set1_epi32(h - 2);
  const __m256i wv = _mm256_set1_epi32(w);
  // A 32-bit gather at A (or C) brings A, B (C, D) in its low bytes: it must stay inside the
  // frame, 4 bytes from the offset.
  const int last = w * h - 4;
  const __m256i lastv = _mm256_set1_epi32(last);
  // Bytes 0 and 1 of each lane to 16-bit halves: A | B << 16.
  const __m256i pairs = _mm256_setr_epi8(0, -1, 1, -1, 4, -1, 5, -1, 8, -1, 9, -1, 12, -1, 13, -1, 0, -1, 1, -1, 4, -1,
                                         5, -1, 8, -1, 9, -1, 12, -1, 13, -1);
  const __m256i low_bytes = _mm256_setr_epi8(0, 4, 8, 12, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 0, 4, 8, 12,
                                             -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1);
  const int* base = reinterpret_cast<const int*>(frame);
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    const Lanes l = split8(q + i, expect ? expect + i : nullptr, diff, fcount, fmask, wlim, hlim);
    if (!l.inside) {
      scalar_span<1>(frame, w, h, f, q, i, i + 8, out);
      continue;
    }
    const __m256i oa = _mm256_add_epi32(_mm256_mullo_epi32(l.y0, wv), l.x0);
    const __m256i oc = _mm256_add_epi32(oa, wv);
    if (!_mm256_testz_si256(_mm256_cmpgt_epi32(oc, lastv), _mm256_cmpgt_epi32(oc, lastv))) {
      scalar_span<1>(frame, w, h, f, q, i, i + 8, out);
      continue;
    }
    const __m256i ga = _mm256_i32gather_epi32(base, oa, 1);
    const __m256i gc = _mm256_i32gather_epi32(base, oc, 1);
    const __m256i v = blend8(_mm256_shuffle_epi8(ga, pairs), _mm256_shuffle_epi8(gc, pairs), l.xf, l.yf, one, half,
                             f2count);
    const __m256i b = _mm256_shuffle_epi8(v, low_bytes);  // 4 bytes a 128-bit lane
    const __m256i packed = _mm256_permutevar8x32_epi32(b, _mm256_setr_epi32(0, 4, 1, 1, 1, 1, 1, 1));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out + i), _mm256_castsi256_si128(packed));
  }
  scalar_span<1>(frame, w, h, f, q, i, n, out);
  return _mm256_testz_si256(diff, diff) && (!expect || same_coords(q + i, expect + i, n - i));
}

// Eight pixels' corner pairs (A, B or C, D) by 8-byte loads at byte offsets o, as each
// channel's (ch_first, ch_second) 16-bit halves, pixels in order.
__attribute__((target("avx2"))) inline void rgb_pairs(const std::uint8_t* frame, const std::int32_t* o, __m256i rg,
                                                      __m256i bb, __m256i (&ch)[3]) {
  const __m256i lo = _mm256_setr_epi64x(load64(frame + o[0]), load64(frame + o[1]), load64(frame + o[4]),
                                        load64(frame + o[5]));
  const __m256i hi = _mm256_setr_epi64x(load64(frame + o[2]), load64(frame + o[3]), load64(frame + o[6]),
                                        load64(frame + o[7]));
  const __m256i rg_lo = _mm256_shuffle_epi8(lo, rg), rg_hi = _mm256_shuffle_epi8(hi, rg);
  ch[0] = _mm256_unpacklo_epi64(rg_lo, rg_hi);
  ch[1] = _mm256_unpackhi_epi64(rg_lo, rg_hi);
  ch[2] = _mm256_unpacklo_epi64(_mm256_shuffle_epi8(lo, bb), _mm256_shuffle_epi8(hi, bb));
}

// RGB: an 8-byte load at A (C) brings A and B (C and D), 3 bytes each.  Eight pixels a
// step, loaded two to a 128-bit lane as (0, 1 | 4, 5) and (2, 3 | 6, 7); pshufb spreads each
// lane to one 32-bit word a pixel and channel, (ch_A, ch_B) as 16-bit halves, and unpacking
// the two vectors' 64-bit halves puts each channel's eight pixels in order.  Each channel then
// blends as the grey pixels do (blend8).
__attribute__((target("avx2"))) bool avx2_row_c3(const std::uint8_t* frame, int w, int h, int f, const Coord* q, int n,
                                                 std::uint8_t* out, const Coord* expect) {
  __m256i diff = _mm256_setzero_si256();
  const __m128i fcount = _mm_cvtsi32_si128(f), f2count = _mm_cvtsi32_si128(2 * f);
  const __m256i fmask = _mm256_set1_epi32((1 << f) - 1), one = _mm256_set1_epi32(1 << f);
  const __m256i half = _mm256_set1_epi32(1 << (2 * f - 1));
  const __m256i wlim = _mm256_set1_epi32(w - 2), hlim = _mm256_set1_epi32(h - 2);
  const __m256i w3 = _mm256_set1_epi32(3 * w);
  const int last = 3 * w * h - 8;  // an 8-byte load stays inside the frame
  const __m256i lastv = _mm256_set1_epi32(last);
  // Per 128-bit lane (pixels p, q at bytes 0..7, 8..15): words R_p, R_q, G_p, G_q and B_p, B_q.
  const __m256i rg = _mm256_setr_epi8(0, -1, 3, -1, 8, -1, 11, -1, 1, -1, 4, -1, 9, -1, 12, -1, 0, -1, 3, -1, 8, -1, 11,
                                      -1, 1, -1, 4, -1, 9, -1, 12, -1);
  const __m256i bb = _mm256_setr_epi8(2, -1, 5, -1, 10, -1, 13, -1, -1, -1, -1, -1, -1, -1, -1, -1, 2, -1, 5, -1, 10,
                                      -1, 13, -1, -1, -1, -1, -1, -1, -1, -1, -1);
  // Bytes R0..R3 G0..G3 B0..B3 of a lane -> R0 G0 B0 R1 G1 B1 ...
  const __m256i interleave = _mm256_setr_epi8(0, 4, 8, 1, 5, 9, 2, 6, 10, 3, 7, 11, -1, -1, -1, -1, 0, 4, 8, 1, 5, 9, 2,
                                              6, 10, 3, 7, 11, -1, -1, -1, -1);
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    const Lanes l = split8(q + i, expect ? expect + i : nullptr, diff, fcount, fmask, wlim, hlim);
    if (!l.inside) {
      scalar_span<3>(frame, w, h, f, q, i, i + 8, out);
      continue;
    }
    const __m256i oa = _mm256_add_epi32(_mm256_mullo_epi32(l.y0, w3), _mm256_add_epi32(l.x0, _mm256_add_epi32(l.x0, l.x0)));
    const __m256i oc = _mm256_add_epi32(oa, w3);
    if (!_mm256_testz_si256(_mm256_cmpgt_epi32(oc, lastv), _mm256_cmpgt_epi32(oc, lastv))) {
      scalar_span<3>(frame, w, h, f, q, i, i + 8, out);
      continue;
    }
    alignas(32) std::int32_t pa[8], pc[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(pa), oa);
    _mm256_store_si256(reinterpret_cast<__m256i*>(pc), oc);
    __m256i ab[3], cd[3];
    rgb_pairs(frame, pa, rg, bb, ab);
    rgb_pairs(frame, pc, rg, bb, cd);
    const __m256i r = blend8(ab[0], cd[0], l.xf, l.yf, one, half, f2count);
    const __m256i g = blend8(ab[1], cd[1], l.xf, l.yf, one, half, f2count);
    const __m256i b = blend8(ab[2], cd[2], l.xf, l.yf, one, half, f2count);
    // Words R0..3 G0..3 | R4..7 G4..7 and B0..3 0 | B4..7 0, bytes, then interleaved.
    const __m256i bytes = _mm256_packus_epi16(_mm256_packus_epi32(r, g), _mm256_packus_epi32(b, _mm256_setzero_si256()));
    const __m256i px = _mm256_shuffle_epi8(bytes, interleave);  // pixels 0..3 | 4..7, 12 bytes each
    std::uint8_t* o = out + std::size_t(i) * 3;
    _mm_storeu_si128(reinterpret_cast<__m128i*>(o), _mm256_castsi256_si128(px));  // (4 bytes past: the next pixels')
    const __m128i upper = _mm256_extracti128_si256(px, 1);
    if (i + 10 <= n) {
      _mm_storeu_si128(reinterpret_cast<__m128i*>(o + 12), upper);
    } else {
      alignas(16) std::uint8_t tail[16];
      _mm_store_si128(reinterpret_cast<__m128i*>(tail), upper);
      std::memcpy(o + 12, tail, 12);
    }
  }
  scalar_span<3>(frame, w, h, f, q, i, n, out);
  return _mm256_testz_si256(diff, diff) && (!expect || same_coords(q + i, expect + i, n - i));
}

bool have_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}

#endif

}  // namespace

void four_point_row_scalar(const std::uint8_t* frame, int w, int h, int channels, int f, const Coord* q, int n,
                           std::uint8_t* out) {
  scalar_row(frame, w, h, channels, f, q, n, out);
}

bool four_point_row_vectorised() {
#if LENSVP_FOUR_POINT_AVX2
  return have_avx2();
#else
  return false;
#endif
}

bool four_point_row(const std::uint8_t* frame, int w, int h, int channels, int f, const Coord* q, int n,
                    std::uint8_t* out, const Coord* expect) {
#if LENSVP_FOUR_POINT_AVX2
  // (3·W·H must fit the vector code's 32-bit offsets.)
  if (have_avx2() && std::uint64_t(w) * std::uint64_t(h) * 3u < (std::uint64_t(1) << 31)) {
    if (channels == 1) return avx2_row_c1(frame, w, h, f, q, n, out, expect);
    if (channels == 3) return avx2_row_c3(frame, w, h, f, q, n, out, expect);
  }
#endif
  scalar_row(frame, w, h, channels, f, q, n, out);
  return !expect || same_coords(q, expect, n);
}

}  // namespace lensvp::core
