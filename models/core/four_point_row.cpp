// The four-point row of four_point_row.h, compiled once per Highway target (foreach_target.h
// re-includes this file) and dispatched at run time (HWY_DYNAMIC_DISPATCH).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/four_point_row.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

#include <algorithm>
#include <cstring>

#include "core/bilinear.h"
#include "core/four_point_row.h"

// The scalar code, once (outside every target's pragmas: it is what a plain x86-64 runs).
#ifndef LENSVP_FOUR_POINT_ROW_SCALAR
#define LENSVP_FOUR_POINT_ROW_SCALAR
namespace lensvp::core::four_point {

template <int C>
std::uint32_t load_px(const std::uint8_t* p) {
  std::uint32_t v = p[0];
  if constexpr (C > 1) v |= std::uint32_t(p[1]) << 8;
  if constexpr (C > 2) v |= std::uint32_t(p[2]) << 16;
  if constexpr (C > 3) v |= std::uint32_t(p[3]) << 24;
  return v;
}

inline bool same_coords(const Coord* a, const Coord* b, int n) {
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
// Instantiated here, so the vector code's calls reach baseline code.
template void scalar_span<1>(const std::uint8_t*, int, int, int, const Coord*, int, int, std::uint8_t*);
template void scalar_span<2>(const std::uint8_t*, int, int, int, const Coord*, int, int, std::uint8_t*);
template void scalar_span<3>(const std::uint8_t*, int, int, int, const Coord*, int, int, std::uint8_t*);
template void scalar_span<4>(const std::uint8_t*, int, int, int, const Coord*, int, int, std::uint8_t*);

inline void scalar_row(const std::uint8_t* frame, int w, int h, int c, int f, const Coord* q, int n,
                       std::uint8_t* out) {
  switch (c) {
    case 1: return scalar_span<1>(frame, w, h, f, q, 0, n, out);
    case 2: return scalar_span<2>(frame, w, h, f, q, 0, n, out);
    case 3: return scalar_span<3>(frame, w, h, f, q, 0, n, out);
    default: return scalar_span<4>(frame, w, h, f, q, 0, n, out);
  }
}

}  // namespace lensvp::core::four_point
#endif  // LENSVP_FOUR_POINT_ROW_SCALAR

HWY_BEFORE_NAMESPACE();
namespace lensvp::core::four_point {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// One lane (SCALAR) or its emulation (EMU128) gains nothing over the scalar code.
#if HWY_TARGET != HWY_SCALAR && HWY_TARGET != HWY_EMU128
#define LENSVP_FOUR_POINT_VECTOR 1

using D32 = hn::ScalableTag<std::int32_t>;
using V32 = hn::Vec<D32>;

// A group of Lanes(D32) pixels: integer parts, fractions, and whether every neighbourhood lies
// inside the image (0 <= x0 < W-1 and 0 <= y0 < H-1: x1 = x0 + 1 and y1 = y0 + 1, no clamp
// changes a corner).  The coordinates are loaded as they lie (x, y pairs) and compared with
// `expect` on those loads.
struct Group {
  V32 x0, y0, xf, yf;
  bool inside;
};

HWY_INLINE Group split_group(D32 d, const Coord* q, const Coord* expect, V32& diff, int f, V32 fmask, V32 wlim,
                             V32 hlim) {
  const std::size_t N = hn::Lanes(d);
  const std::int32_t* p = &q->x;
  const V32 lo = hn::LoadU(d, p), hi = hn::LoadU(d, p + N);
  if (expect) {
    const std::int32_t* e = &expect->x;
    diff = hn::Or(diff, hn::Or(hn::Xor(lo, hn::LoadU(d, e)), hn::Xor(hi, hn::LoadU(d, e + N))));
  }
  const V32 x = hn::ConcatEven(d, hi, lo), y = hn::ConcatOdd(d, hi, lo);
  Group g;
  g.x0 = hn::ShiftRightSame(x, f);
  g.y0 = hn::ShiftRightSame(y, f);
  g.xf = hn::And(x, fmask);
  g.yf = hn::And(y, fmask);
  const auto outside = hn::Or(hn::Lt(hn::Or(g.x0, g.y0), hn::Zero(d)), hn::Or(hn::Gt(g.x0, wlim), hn::Gt(g.y0, hlim)));
  g.inside = hn::AllFalse(d, outside);
  return g;
}

// Per pixel (a 32-bit lane) of one channel: ab holds A in bits 0..15 and B in 16..31, cd C and
// D, wx (2^F - xf, xf) likewise.  top = A(2^F - xf) + B xf by a pairwise multiply-add, then
// v = top·2^F + (bottom - top)·yf (= top(2^F - yf) + bottom yf), rounded half up, >> 2F: the
// integers of bilinear_genuine_px.
HWY_INLINE V32 blend(D32 d, V32 ab, V32 cd, V32 wx, V32 yf, int f, V32 half) {
  const hn::Repartition<std::int16_t, D32> d16;
  V32 unused = hn::Zero(d);
  const V32 top = hn::ReorderWidenMulAccumulate(d, hn::BitCast(d16, ab), hn::BitCast(d16, wx), hn::Zero(d), unused);
  const V32 bottom = hn::ReorderWidenMulAccumulate(d, hn::BitCast(d16, cd), hn::BitCast(d16, wx), hn::Zero(d), unused);
  const V32 v = hn::Add(hn::ShiftLeftSame(top, f), hn::Mul(hn::Sub(bottom, top), yf));
  return hn::ShiftRightSame(hn::Add(v, half), 2 * f);
}

// Bytes (lo, hi) of each 32-bit lane to its 16-bit halves: a table for TableLookupBytesOr0.
HWY_INLINE hn::Vec<hn::Repartition<std::uint8_t, D32>> pair_table(int lo, int hi) {
  const hn::Repartition<std::uint8_t, D32> d8;
  alignas(16) std::uint8_t t[16];
  for (int k = 0; k < 4; ++k) {
    t[4 * k] = std::uint8_t(lo < 0 ? 0x80 : 4 * k + lo);
    t[4 * k + 1] = 0x80;
    t[4 * k + 2] = std::uint8_t(hi < 0 ? 0x80 : 4 * k + hi);
    t[4 * k + 3] = 0x80;
  }
  return hn::LoadDup128(d8, t);
}

template <class VT>
HWY_INLINE V32 pairs(D32 d, V32 g, VT table) {
  const hn::Repartition<std::uint8_t, D32> d8;
  return hn::BitCast(d, hn::TableLookupBytesOr0(hn::BitCast(d8, g), table));
}

// The loads stay inside the frame by construction, for inside groups: with x0 <= W-2 and
// y0 <= H-2, corner D's last byte, the furthest any load reaches, is at most the frame's last.
//   C = 1: a 32-bit gather at A's offset o brings A, B in bytes 0, 1 (reads o..o+3 <= (H-1)W+1);
//          one at C's offset minus 2 brings C, D in bytes 2, 3 (reads up to D).
//   C = 3: see RowC3.
bool RowC1(const std::uint8_t* frame, int w, int h, int f, const Coord* q, int n, std::uint8_t* out,
           const Coord* expect) {
  const D32 d;
  const hn::Rebind<std::uint8_t, D32> d8;
  const int N = int(hn::Lanes(d));
  const V32 fmask = hn::Set(d, (1 << f) - 1), one = hn::Set(d, 1 << f), half = hn::Set(d, 1 << (2 * f - 1));
  const V32 wlim = hn::Set(d, w - 2), hlim = hn::Set(d, h - 2), wv = hn::Set(d, w), wv2 = hn::Set(d, w - 2);
  const auto ab_table = pair_table(0, 1), cd_table = pair_table(2, 3);
  const std::int32_t* base = reinterpret_cast<const std::int32_t*>(frame);
  V32 diff = hn::Zero(d);
  int i = 0;
  for (; i + N <= n; i += N) {
    const Group g = split_group(d, q + i, expect ? expect + i : nullptr, diff, f, fmask, wlim, hlim);
    if (!g.inside) {
      scalar_span<1>(frame, w, h, f, q, i, i + N, out);
      continue;
    }
    const V32 oa = hn::Add(hn::Mul(g.y0, wv), g.x0);
    const V32 ab = pairs(d, hn::GatherOffset(d, base, oa), ab_table);
    const V32 cd = pairs(d, hn::GatherOffset(d, base, hn::Add(oa, wv2)), cd_table);
    const V32 wx = hn::Or(hn::Sub(one, g.xf), hn::ShiftLeft<16>(g.xf));
    hn::StoreU(hn::DemoteTo(d8, blend(d, ab, cd, wx, g.yf, f, half)), d8, out + i);
  }
  scalar_span<1>(frame, w, h, f, q, i, n, out);
  return hn::AllTrue(d, hn::Eq(diff, hn::Zero(d))) && (!expect || same_coords(q + i, expect + i, n - i));
}

// Bytes of each 64-bit lane to 16-bit pairs in its two 32-bit words: word 0 (lo0, hi0),
// word 1 (lo1, hi1) (a negative byte: zero).
HWY_INLINE hn::Vec<hn::Repartition<std::uint8_t, D32>> pair_table64(int lo0, int hi0, int lo1, int hi1) {
  const hn::Repartition<std::uint8_t, D32> d8;
  alignas(16) std::uint8_t t[16];
  const int src[4] = {lo0, hi0, lo1, hi1};
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 4; ++j) {
      t[8 * k + 2 * j] = std::uint8_t(src[j] < 0 ? 0x80 : 8 * k + src[j]);
      t[8 * k + 2 * j + 1] = 0x80;
    }
  return hn::LoadDup128(d8, t);
}

// One row's corner pairs (A, B or C, D) of a group, as each channel's 16-bit pairs a pixel,
// from 8-byte loads at byte offsets o (the tables pick the six bytes of the two pixels).
struct Channels {
  V32 r, g, b;
};
template <class VT>
HWY_INLINE Channels row_pairs(D32 d, const std::uint8_t* frame, V32 o, VT rg_table, VT b_table) {
  const hn::Repartition<std::int64_t, D32> d64;
  // Loads a lane rather than hardware gathers: the faster form on the CPUs measured (Zen 4).
  constexpr std::size_t kMax = hn::MaxLanes(D32());
  const std::size_t N = hn::Lanes(d);
  alignas(64) std::int32_t off[kMax];
  alignas(64) std::int64_t v[kMax];
  hn::Store(o, d, off);
  for (std::size_t k = 0; k < N; ++k) std::memcpy(&v[k], frame + off[k], 8);
  const auto lo = hn::Load(d64, v), hi = hn::Load(d64, v + N / 2);
  const V32 rg_lo = pairs(d, hn::BitCast(d, lo), rg_table), rg_hi = pairs(d, hn::BitCast(d, hi), rg_table);
  Channels c;
  c.r = hn::ConcatEven(d, rg_hi, rg_lo);
  c.g = hn::ConcatOdd(d, rg_hi, rg_lo);
  c.b = hn::ConcatEven(d, pairs(d, hn::BitCast(d, hi), b_table), pairs(d, hn::BitCast(d, lo), b_table));
  return c;
}

// RGB: an 8-byte load at A's offset brings A and B in bytes 0..5 (reads up to (H-1)·3W + 1);
// one at C's offset minus 2 brings C and D in bytes 2..7 (ending at D's last byte).
bool RowC3(const std::uint8_t* frame, int w, int h, int f, const Coord* q, int n, std::uint8_t* out,
           const Coord* expect) {
  const D32 d;
  const hn::Rebind<std::uint8_t, D32> d8;
  const int N = int(hn::Lanes(d));
  const V32 fmask = hn::Set(d, (1 << f) - 1), one = hn::Set(d, 1 << f), half = hn::Set(d, 1 << (2 * f - 1));
  const V32 wlim = hn::Set(d, w - 2), hlim = hn::Set(d, h - 2), w3 = hn::Set(d, 3 * w), w3m2 = hn::Set(d, 3 * w - 2);
  const auto ab_rg = pair_table64(0, 3, 1, 4), ab_b = pair_table64(2, 5, -1, -1);
  const auto cd_rg = pair_table64(2, 5, 3, 6), cd_b = pair_table64(4, 7, -1, -1);
  V32 diff = hn::Zero(d);
  int i = 0;
  for (; i + N <= n; i += N) {
    const Group g = split_group(d, q + i, expect ? expect + i : nullptr, diff, f, fmask, wlim, hlim);
    if (!g.inside) {
      scalar_span<3>(frame, w, h, f, q, i, i + N, out);
      continue;
    }
    const V32 oa = hn::Add(hn::Mul(g.y0, w3), hn::Add(g.x0, hn::Add(g.x0, g.x0)));
    const Channels ab = row_pairs(d, frame, oa, ab_rg, ab_b);
    const Channels cd = row_pairs(d, frame, hn::Add(oa, w3m2), cd_rg, cd_b);
    const V32 wx = hn::Or(hn::Sub(one, g.xf), hn::ShiftLeft<16>(g.xf));
    const V32 r = blend(d, ab.r, cd.r, wx, g.yf, f, half);
    const V32 gr = blend(d, ab.g, cd.g, wx, g.yf, f, half);
    const V32 b = blend(d, ab.b, cd.b, wx, g.yf, f, half);
    hn::StoreInterleaved3(hn::DemoteTo(d8, r), hn::DemoteTo(d8, gr), hn::DemoteTo(d8, b), d8,
                          out + std::size_t(i) * 3);
  }
  scalar_span<3>(frame, w, h, f, q, i, n, out);
  return hn::AllTrue(d, hn::Eq(diff, hn::Zero(d))) && (!expect || same_coords(q + i, expect + i, n - i));
}

#endif  // vector target

bool Row(const std::uint8_t* frame, int w, int h, int c, int f, const Coord* q, int n, std::uint8_t* out,
         const Coord* expect) {
#ifdef LENSVP_FOUR_POINT_VECTOR
  // (3·W·H must fit the 32-bit gather offsets.)
  if (std::uint64_t(w) * std::uint64_t(h) * 3u < (std::uint64_t(1) << 31)) {
    if (c == 1) return RowC1(frame, w, h, f, q, n, out, expect);
    if (c == 3) return RowC3(frame, w, h, f, q, n, out, expect);
  }
#endif
  scalar_row(frame, w, h, c, f, q, n, out);
  return !expect || same_coords(q, expect, n);
}

#ifdef LENSVP_FOUR_POINT_VECTOR
bool Vectorised() { return true; }
#undef LENSVP_FOUR_POINT_VECTOR
#else
bool Vectorised() { return false; }
#endif

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace lensvp::core::four_point
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace lensvp::core {
namespace four_point {
HWY_EXPORT(Row);
HWY_EXPORT(Vectorised);
HWY_EXPORT(TargetName);
}  // namespace four_point

bool four_point_row(const std::uint8_t* frame, int w, int h, int channels, int f, const Coord* q, int n,
                    std::uint8_t* out, const Coord* expect) {
  return HWY_DYNAMIC_DISPATCH(four_point::Row)(frame, w, h, channels, f, q, n, out, expect);
}

void four_point_row_scalar(const std::uint8_t* frame, int w, int h, int channels, int f, const Coord* q, int n,
                           std::uint8_t* out) {
  four_point::scalar_row(frame, w, h, channels, f, q, n, out);
}

bool four_point_row_vectorised() { return HWY_DYNAMIC_DISPATCH(four_point::Vectorised)(); }

std::vector<std::int64_t> four_point_row_targets() { return hwy::SupportedAndGeneratedTargets(); }
std::string four_point_row_target() { return HWY_DYNAMIC_DISPATCH(four_point::TargetName)(); }

}  // namespace lensvp::core
#endif  // HWY_ONCE
