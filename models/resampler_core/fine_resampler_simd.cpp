// The row units and conversions of fine_resampler_simd.h, compiled once per Highway target
// (foreach_target.h re-includes this file) and dispatched at run time (HWY_DYNAMIC_DISPATCH).
//
// The FIR sums use 16-bit multiplies that add pairs (ReorderWidenMulAccumulate: x86's pmaddwd):
// a sample s enters as the int16 s - 32768 (its top bit flipped), so sum(c·s) =
// sum(c·(s - 32768)) + 32768·sum(c), and the bank's per-phase bias carries that term and the
// rounding.  The clamp to [0, 65535] is the signed 16-bit saturation of v - 32768.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "resampler_core/fine_resampler_simd.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

#include <cstring>

#include "resampler_core/fine_resampler_simd.h"

HWY_BEFORE_NAMESPACE();
namespace lensvp::resampler::simd {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Samples a horizontal plane carries beyond each end, copies of its border sample: every
// window (|D| < 32 px, first tap >= -8, 16 samples at most) lies inside them.
constexpr int kMargin = 64;

#if HWY_TARGET != HWY_SCALAR

// Sum of one madd into acc (sum1: the odd products on targets that keep them apart).
template <class D32, class V16>
HWY_INLINE hn::Vec<D32> MulPairs(D32 d32, V16 a, V16 b, hn::Vec<D32> acc) {
  hn::Vec<D32> odd = hn::Zero(d32);
  acc = hn::ReorderWidenMulAccumulate(d32, a, b, acc, odd);
  return hn::RearrangeToOddPlusEven(acc, odd);
}

// v (int32) -> round, clamp to [0, 65535] as v - 32768 in int32 (the pack saturates it).
template <class D32>
HWY_INLINE hn::Vec<D32> Finish(D32 d32, hn::Vec<D32> acc, int frac_bits) {
  return hn::Sub(hn::ShiftRightSame(acc, frac_bits), hn::Set(d32, 32768));
}

// Samples [off, off + Lanes) of a vertical run: win[0..2·NP) the window rows (those beyond the
// bank's taps have coefficient 0; with ODD taps the last row is paired with itself under a zero
// coefficient, so it is loaded once), pairs[j] the coefficients of rows 2j and 2j+1 in each lane pair.
template <int NP, bool ODD, class D16>
HWY_INLINE void VerticalVector(D16 d16, const std::uint16_t* const* win, std::ptrdiff_t off,
                               const std::int32_t* pairs, std::int32_t bias, int frac_bits, std::uint16_t* out) {
  const hn::Repartition<std::int32_t, D16> d32;
  const hn::RebindToUnsigned<D16> du;
  const auto flip = hn::Set(d16, std::int16_t(-32768));
  auto lo = hn::Set(d32, bias), hi = lo;
  for (int j = 0; j < NP; ++j) {
    const auto a = hn::Xor(hn::BitCast(d16, hn::LoadU(du, win[2 * j] + off)), flip);
    const auto b = (ODD && j == NP - 1) ? a : hn::Xor(hn::BitCast(d16, hn::LoadU(du, win[2 * j + 1] + off)), flip);
    const auto cp = hn::BitCast(d16, hn::Set(d32, pairs[j]));
    lo = MulPairs(d32, hn::InterleaveLower(d16, a, b), cp, lo);
    hi = MulPairs(d32, hn::InterleaveUpper(d16, a, b), cp, hi);
  }
  // The pack works per 128-bit block, as the interleaves did: samples come out in order.
  const auto v = hn::ReorderDemote2To(d16, Finish(d32, lo, frac_bits), Finish(d32, hi, frac_bits));
  hn::StoreU(hn::BitCast(du, hn::Xor(v, flip)), du, out + off);
}

// Vectors of descriptor D over samples [c, n) while a whole one fits the run, or the run's
// rest is more than half of one and it may write past the run's end (up to `room`).
template <int NP, bool ODD, class D>
HWY_INLINE std::size_t VerticalTier(D d, bool last_tier, const std::uint16_t* const* win, std::ptrdiff_t begin,
                                    const std::int32_t* pairs, std::int32_t bias, int frac_bits, std::size_t c,
                                    std::size_t n, std::size_t room, std::uint16_t* vert) {
  const std::size_t L = hn::Lanes(d);
  while (c < n && c + L <= room && (last_tier || n - c > L / 2)) {
    VerticalVector<NP, ODD>(d, win, begin + std::ptrdiff_t(c), pairs, bias, frac_bits, vert);
    c += L;
  }
  return c;
}

// n samples of a run from column `begin` (samples); may write up to `room` samples (columns
// of later runs, which rewrite them).  Returns the samples done; the caller does the rest one
// by one.  Narrower vectors for the ends: most runs are 9..24 samples.
template <int NP, bool ODD>
std::size_t VerticalSamples(const std::uint16_t* const* win, std::ptrdiff_t begin, const std::int32_t* pairs,
                            std::int32_t bias, int frac_bits, std::size_t n, std::size_t room, std::uint16_t* vert) {
  std::size_t c = 0;
  c = VerticalTier<NP, ODD>(hn::ScalableTag<std::int16_t>(), false, win, begin, pairs, bias, frac_bits, c, n, room,
                            vert);
#if HWY_MAX_BYTES >= 64
  c = VerticalTier<NP, ODD>(hn::CappedTag<std::int16_t, 16>(), false, win, begin, pairs, bias, frac_bits, c, n, room,
                            vert);
#endif
  c = VerticalTier<NP, ODD>(hn::CappedTag<std::int16_t, 8>(), true, win, begin, pairs, bias, frac_bits, c, n, room,
                            vert);
  return std::min(c, n);
}

#endif  // HWY_TARGET != HWY_SCALAR

bool VerticalRow(const VerticalRun* runs, std::size_t nruns, int lo, int hi, const std::uint16_t* const* rows,
                 int first, int last, int last_row, int channels, int total, const Bank16& bank, std::uint16_t* vert) {
#if HWY_TARGET == HWY_SCALAR
  (void)runs, (void)nruns, (void)lo, (void)hi, (void)rows, (void)first, (void)last, (void)last_row, (void)channels, (void)total, (void)bank,
      (void)vert;
  return false;  // one lane: the caller's scalar loops are the faster form
#else
  const int T = bank.taps, K = bank.width;
  if (nruns == 0) return true;
  // The rows every run's window reads, the clamp to the image done once: ext[i] is input row
  // clamp(lo + i); a run's window is ext + (first_row - lo).
  thread_local std::vector<const std::uint16_t*> ext;
  ext.resize(std::size_t(hi - lo + K));
  // Rows past the taps (coefficient 0) may lie beyond the caller's table: any of its rows will do.
  for (int i = 0; i < hi - lo + K; ++i)
    ext[std::size_t(i)] = rows[std::clamp(std::clamp(lo + i, 0, last_row), first, last) - first];
  const bool odd = T % 2 == 1 && T + 1 == K;
  for (std::size_t i = 0; i < nruns; ++i) {
    const VerticalRun& r = runs[i];
    const std::uint16_t* const* win = ext.data() + (r.first_row - lo);
    const std::ptrdiff_t begin = std::ptrdiff_t(r.begin) * channels;
    const std::size_t n = std::size_t(r.end - r.begin) * std::size_t(channels), room = std::size_t(total - begin);
    const std::int32_t* pairs = bank.pairs + std::size_t(r.phase) * std::size_t(K / 2);
    const std::int32_t bias = bank.bias[r.phase];
    std::size_t done;
    if (K == 8)
      done = odd ? VerticalSamples<4, true>(win, begin, pairs, bias, bank.frac_bits, n, room, vert)
                 : VerticalSamples<4, false>(win, begin, pairs, bias, bank.frac_bits, n, room, vert);
    else
      done = odd ? VerticalSamples<8, true>(win, begin, pairs, bias, bank.frac_bits, n, room, vert)
                 : VerticalSamples<8, false>(win, begin, pairs, bias, bank.frac_bits, n, room, vert);
    if (done < n) {
      const std::uint16_t* w[16];
      for (int k = 0; k < T; ++k) w[k] = win[k] + begin + std::ptrdiff_t(done);
      scalar::vertical_samples(w, bank.coef32 + std::size_t(r.phase) * std::size_t(T), T, bank.frac_bits,
                               int(n - done), vert + begin + std::ptrdiff_t(done));
    }
  }
  return true;
#endif
}

#if HWY_TARGET != HWY_SCALAR

// A vector of 128-bit blocks, block b loaded from base + offs[b] (8 lanes of 16 bits each).
template <class D>
HWY_INLINE hn::Vec<D> LoadBlocks(D d, const hn::TFromD<D>* base, const std::int32_t* offs) {
  if constexpr (hn::MaxLanes(D()) * sizeof(hn::TFromD<D>) <= 16) {
    return hn::LoadU(d, base + offs[0]);
  } else {
    const hn::Half<D> dh;
    constexpr std::size_t kHalfBlocks = hn::MaxLanes(hn::Half<D>()) * sizeof(hn::TFromD<D>) / 16;
    return hn::Combine(d, LoadBlocks(dh, base, offs + kHalfBlocks), LoadBlocks(dh, base, offs));
  }
}

// Lane i of block b: the sum of the four lanes of r[i]'s block b.
template <class D32>
HWY_INLINE hn::Vec<D32> SumLanesX4(D32 d32, const hn::Vec<D32>* r) {
  const hn::Repartition<std::int64_t, D32> d64;
  const auto s01 = hn::Add(hn::InterleaveLower(d32, r[0], r[1]), hn::InterleaveUpper(d32, r[0], r[1]));
  const auto s23 = hn::Add(hn::InterleaveLower(d32, r[2], r[3]), hn::InterleaveUpper(d32, r[2], r[3]));
  const auto a = hn::BitCast(d64, s01), b = hn::BitCast(d64, s23);
  return hn::Add(hn::BitCast(d32, hn::InterleaveLower(d64, a, b)), hn::BitCast(d32, hn::InterleaveUpper(d64, a, b)));
}

// Output pixels [x, x + Lanes(int32)) whose windows lie inside the planes: pixel x + 4b + i is
// block b of sum i, so one madd makes a pixel's window and the four-lane sums come out in order.
template <int C, int KB>
HWY_INLINE void HorizontalGroup(const std::uint16_t* const* plane, const std::int32_t* start,
                                const std::uint8_t* phase, const Bank16& bank, int x, std::uint16_t* out) {
  const hn::ScalableTag<std::int32_t> d32;
  const hn::Repartition<std::int16_t, decltype(d32)> d16;
  const hn::RebindToUnsigned<decltype(d16)> du16;
  const hn::Rebind<std::int16_t, decltype(d32)> dh16;  // one int16 per int32 lane
  const hn::RebindToUnsigned<decltype(dh16)> duh16;
  const hn::Rebind<std::uint8_t, decltype(d32)> d8;
  constexpr int B = int(hn::MaxLanes(decltype(d32)())) / 4;
  const int K = 8 * KB;
  std::int32_t so[4][B], co[4][B];
  for (int i = 0; i < 4; ++i)
    for (int b = 0; b < B; ++b) {
      so[i][b] = start[x + 4 * b + i];
      co[i][b] = K * phase[x + 4 * b + i];
    }
  hn::Vec<decltype(d16)> cv[4][KB];
  for (int i = 0; i < 4; ++i)
    for (int t = 0; t < KB; ++t) cv[i][t] = LoadBlocks(d16, bank.coef + 8 * t, co[i]);
  const auto bias = bank.uniform_bias
                        ? hn::Set(d32, bank.bias[0])
                        : hn::GatherIndex(d32, bank.bias, hn::BitCast(d32, hn::PromoteTo(hn::RebindToUnsigned<decltype(d32)>(), hn::LoadU(d8, phase + x))));
  const auto flip = hn::Set(d16, std::int16_t(-32768));
  const auto fliph = hn::Set(dh16, std::int16_t(-32768));
  hn::Vec<decltype(duh16)> res[C];
  for (int ch = 0; ch < C; ++ch) {
    hn::Vec<decltype(d32)> r[4];
    for (int i = 0; i < 4; ++i) {
      r[i] = hn::Zero(d32);
      for (int t = 0; t < KB; ++t) {
        const auto s = hn::Xor(hn::BitCast(d16, LoadBlocks(du16, plane[ch] + 8 * t, so[i])), flip);
        r[i] = MulPairs(d32, s, cv[i][t], r[i]);
      }
    }
    const auto v = Finish(d32, hn::Add(SumLanesX4(d32, r), bias), bank.frac_bits);
    res[ch] = hn::BitCast(duh16, hn::Xor(hn::DemoteTo(dh16, v), fliph));
  }
  if constexpr (C == 3)
    hn::StoreInterleaved3(res[0], res[1], res[2], duh16, out + 3 * std::ptrdiff_t(x));
  else
    hn::StoreU(res[0], duh16, out + x);
}

template <int C, int KB>
void HorizontalPixels(const std::uint16_t* vert, int width, const std::int32_t* start, const std::uint8_t* phase,
                      const Bank16& bank, std::uint16_t* out) {
  // The row in planes with replicated margins: a window past the row's end reads the border
  // sample, as the clamp of the scalar unit does.
  thread_local std::vector<std::uint16_t> store;
  const std::size_t stride = std::size_t(width) + 2 * kMargin;
  if (store.size() < stride * C) store.resize(stride * C);
  const std::uint16_t* plane[C];
  std::uint16_t* p[C];
  for (int ch = 0; ch < C; ++ch) plane[ch] = p[ch] = store.data() + std::size_t(ch) * stride + kMargin;
  int i = 0;
  if constexpr (C == 3) {
    const hn::ScalableTag<std::uint16_t> du;
    const int L = int(hn::Lanes(du));
    for (; i + L <= width; i += L) {
      hn::Vec<decltype(du)> a, b, c;
      hn::LoadInterleaved3(du, vert + 3 * std::ptrdiff_t(i), a, b, c);
      hn::StoreU(a, du, p[0] + i);
      hn::StoreU(b, du, p[1] + i);
      hn::StoreU(c, du, p[2] + i);
    }
  }
  for (; i < width; ++i)
    for (int ch = 0; ch < C; ++ch) p[ch][i] = vert[std::ptrdiff_t(i) * C + ch];
  for (int ch = 0; ch < C; ++ch) {
    std::fill(p[ch] - kMargin, p[ch], p[ch][0]);
    std::fill(p[ch] + width, p[ch] + width + kMargin, p[ch][width - 1]);
  }
  const int N = int(hn::Lanes(hn::ScalableTag<std::int32_t>()));
  const int K = 8 * KB;
  int x = 0;
  while (x < width) {
    bool inside = x + N <= width;
    for (int j = 0; inside && j < N; ++j) inside = start[x + j] >= -kMargin && start[x + j] + K <= width + kMargin;
    if (inside) {
      HorizontalGroup<C, KB>(plane, start, phase, bank, x, out);
      x += N;
      continue;
    }
    const int end = std::min(width, x + N);
    for (; x < end; ++x)
      scalar::horizontal_pixel(vert, width, C, start[x], bank.coef32 + std::size_t(phase[x]) * std::size_t(bank.taps),
                               bank.taps, bank.frac_bits, out + std::ptrdiff_t(x) * C);
  }
}

#endif  // HWY_TARGET != HWY_SCALAR

bool HorizontalRow(const std::uint16_t* vert, int width, int channels, const std::int32_t* start,
                   const std::uint8_t* phase, const Bank16& bank, std::uint16_t* out) {
#if HWY_TARGET != HWY_SCALAR
  if (channels == 3) {
    if (bank.width == 8) HorizontalPixels<3, 1>(vert, width, start, phase, bank, out);
    else HorizontalPixels<3, 2>(vert, width, start, phase, bank, out);
    return true;
  }
  if (channels == 1) {
    if (bank.width == 8) HorizontalPixels<1, 1>(vert, width, start, phase, bank, out);
    else HorizontalPixels<1, 2>(vert, width, start, phase, bank, out);
    return true;
  }
#endif
  (void)vert, (void)width, (void)channels, (void)start, (void)phase, (void)bank, (void)out;
  return false;  // other channel counts, or one lane: the caller's scalar loops
}

void Widen8To16(const std::uint8_t* in, std::uint16_t* out, std::size_t n) {
  const hn::ScalableTag<std::uint16_t> du;
  const hn::Rebind<std::uint8_t, decltype(du)> d8;
  const std::size_t L = hn::Lanes(du);
  std::size_t i = 0;
  for (; i + L <= n; i += L) hn::StoreU(hn::ShiftLeft<8>(hn::PromoteTo(du, hn::LoadU(d8, in + i))), du, out + i);
  for (; i < n; ++i) out[i] = static_cast<std::uint16_t>(in[i] << 8);
}

void Narrow16To8(const std::uint16_t* in, std::uint8_t* out, std::size_t n) {
  const hn::ScalableTag<std::uint16_t> du;
  const hn::RebindToSigned<decltype(du)> di;
  const hn::Rebind<std::uint8_t, decltype(du)> d8;
  const std::size_t L = hn::Lanes(du);
  const auto half = hn::Set(du, std::uint16_t(128));
  std::size_t i = 0;
  // (s + 128) >> 8 saturating at 65535 is 255 exactly where min(255, ...) cuts.
  for (; i + L <= n; i += L) {
    const auto v = hn::ShiftRight<8>(hn::SaturatedAdd(hn::LoadU(du, in + i), half));
    hn::StoreU(hn::DemoteTo(d8, hn::BitCast(di, v)), d8, out + i);
  }
  for (; i < n; ++i) out[i] = static_cast<std::uint8_t>(std::min(255, (int(in[i]) + 128) >> 8));
}

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace lensvp::resampler::simd
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace lensvp::resampler::simd {

HWY_EXPORT(VerticalRow);
HWY_EXPORT(HorizontalRow);
HWY_EXPORT(Widen8To16);
HWY_EXPORT(Narrow16To8);
HWY_EXPORT(TargetName);

bool vertical_row(const VerticalRun* runs, std::size_t nruns, int lo, int hi, const std::uint16_t* const* rows,
                  int first, int last, int last_row, int channels, int total, const Bank16& bank, std::uint16_t* vert) {
  return HWY_DYNAMIC_DISPATCH(VerticalRow)(runs, nruns, lo, hi, rows, first, last, last_row, channels, total, bank,
                                           vert);
}
bool horizontal_row(const std::uint16_t* vert, int width, int channels, const std::int32_t* start,
                    const std::uint8_t* phase, const Bank16& bank, std::uint16_t* out) {
  return HWY_DYNAMIC_DISPATCH(HorizontalRow)(vert, width, channels, start, phase, bank, out);
}
void widen_8_to_16(const std::uint8_t* in, std::uint16_t* out, std::size_t n) {
  HWY_DYNAMIC_DISPATCH(Widen8To16)(in, out, n);
}
void narrow_16_to_8(const std::uint16_t* in, std::uint8_t* out, std::size_t n) {
  HWY_DYNAMIC_DISPATCH(Narrow16To8)(in, out, n);
}

std::vector<std::int64_t> targets() { return hwy::SupportedAndGeneratedTargets(); }
std::string target_name(std::int64_t target) { return hwy::TargetName(target); }
std::string dispatched_target() { return HWY_DYNAMIC_DISPATCH(TargetName)(); }
void force_target(std::int64_t target) { hwy::SetSupportedTargetsForTest(target); }

}  // namespace lensvp::resampler::simd
#endif  // HWY_ONCE
