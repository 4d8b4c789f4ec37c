// The SIMD row units and conversions (Google Highway) against the scalar reference, bit for
// bit, on every dispatch target this build compiled and this CPU runs: Highway's portable
// baseline (SCALAR or EMU128: what an x86-64 machine without SSSE3 runs), SSSE3 (the least
// x86 SIMD target), SSE4, AVX2, AVX-512 (AVX3).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "resampler_core/fine_resampler.h"
#include "resampler_core/fine_resampler_simd.h"

using namespace lensvp;
using namespace lensvp::resampler;

namespace {

DisplacementMesh barrel(int w, int h, double k, int sq) {
  core::CorrectionConfig cfg;
  cfg.width = w;
  cfg.height = h;
  cfg.k = k;
  return mesh_from_barrel(cfg, sq);
}

// Samples with the extremes over-represented: saturation at both ends must match too.
std::vector<std::uint16_t> random_samples(std::size_t n, std::mt19937& rng) {
  std::uniform_int_distribution<int> any(0, 65535), pick(0, 9);
  std::vector<std::uint16_t> v(n);
  for (auto& s : v) {
    const int p = pick(rng);
    s = std::uint16_t(p == 0 ? 0 : p == 1 ? 65535 : any(rng));
  }
  return v;
}

// Each target in turn, then the dispatch back to the best one.
class EveryTarget : public ::testing::Test {
 protected:
  void TearDown() override { simd::force_target(0); }
  template <class F>
  void each(F&& check) {
    const std::vector<std::int64_t> targets = simd::targets();
    ASSERT_FALSE(targets.empty());
    for (std::int64_t t : targets) {
      simd::force_target(t);
      const std::string name = simd::target_name(t);
      ASSERT_EQ(simd::dispatched_target(), name);  // the dispatch really runs that target
      SCOPED_TRACE("target " + name);
      check();
    }
  }
};

// Every output row through both units, SIMD and reference, on random rows; `vert_in` random
// intermediate rows too, so the horizontal unit sees full-range samples whatever the vertical gives.
void expect_rows_identical(const FineResampler& r, int channels, unsigned seed) {
  std::mt19937 rng(seed);
  const int w = r.width(), h = r.height(), n = w * channels;
  const std::size_t rows_n = static_cast<std::size_t>(h), len = static_cast<std::size_t>(n);
  std::vector<std::vector<std::uint16_t>> image(rows_n);
  for (auto& row : image) row = random_samples(len, rng);
  std::vector<const std::uint16_t*> rows(rows_n);
  for (int y = 0; y < h; ++y) rows[std::size_t(y)] = image[std::size_t(y)].data();
  std::vector<std::uint16_t> v1(len), v2(len), o1(len), o2(len);
  for (int y = 0; y < h; ++y) {
    // Only the rows the row reads, as the platform's line buffer gives them: null pointers
    // either side, so a read of any other row fails.
    const auto [first, last] = r.input_rows(y);
    std::vector<const std::uint16_t*> table(std::size_t(last - first + 1) + 64, nullptr);
    std::copy(rows.begin() + first, rows.begin() + last + 1, table.begin() + 32);
    r.vertical_row(y, table.data() + 32, v1.data(), channels);
    r.vertical_row_reference(y, table.data() + 32, v2.data(), channels);
    ASSERT_EQ(v1, v2) << "vertical row " << y;
    const std::vector<std::uint16_t> vert = (y % 2) ? v1 : random_samples(len, rng);
    r.horizontal_row(y, vert.data(), o1.data(), channels);
    r.horizontal_row_reference(y, vert.data(), o2.data(), channels);
    ASSERT_EQ(o1, o2) << "horizontal row " << y;
  }
}

}  // namespace

TEST_F(EveryTarget, BuildHasTheBaselineAndTheWideTargets) {
  std::vector<std::string> names;
  for (std::int64_t t : simd::targets()) names.push_back(simd::target_name(t));
  // The portable baseline is always compiled (SCALAR with GCC before 12.3, which Highway
  // keeps off EMU128; EMU128 otherwise): what a machine without SSSE3 runs.  The x86 SIMD
  // targets are there wherever the CPU has them.
  ASSERT_FALSE(names.empty());
  EXPECT_TRUE(names.back() == "SCALAR" || names.back() == "EMU128") << names.back();
#if defined(__x86_64__)
  if (__builtin_cpu_supports("ssse3")) {
    EXPECT_NE(std::find(names.begin(), names.end(), "SSSE3"), names.end());
  }
  if (__builtin_cpu_supports("avx2")) {
    EXPECT_NE(std::find(names.begin(), names.end(), "AVX2"), names.end());
  }
  if (__builtin_cpu_supports("avx512bw")) {
    EXPECT_NE(std::find(names.begin(), names.end(), "AVX3"), names.end());
  }
#endif
}

TEST_F(EveryTarget, DefaultLensRowsEqualTheReference) {
  const FineResampler r(mesh_from_barrel(default_lens(), kDefaultSquare), make_fir_bank());
  ASSERT_TRUE(r.simd());
  each([&] {
    expect_rows_identical(r, 3, 1);
    expect_rows_identical(r, 1, 2);
  });
}

TEST_F(EveryTarget, EveryTapCountAndPhaseCountEqualsTheReference) {
  // Odd widths (tails of every length), meshes that move the windows both ways, taps 2..16
  // (one and two 8-sample blocks), phases 2..256, every window.
  struct Case { int w, h, taps, phases; Window win; double k; };
  const std::vector<Case> cases = {
      {97, 41, 2, 2, Window::lanczos, 0.05},   {101, 37, 3, 256, Window::hann, 0.02},
      {64, 33, 4, 16, Window::blackman, 0.06}, {77, 35, 5, 7, Window::lanczos, 0.03},
      {129, 45, 6, 64, Window::lanczos, 0.05}, {131, 41, 7, 16, Window::lanczos, 0.08},
      {33, 31, 8, 32, Window::hann, 0.05},     {95, 41, 9, 16, Window::lanczos, 0.04},
      {61, 43, 12, 128, Window::blackman, 0.05}, {47, 45, 15, 3, Window::lanczos, 0.04},
      {150, 47, 16, 256, Window::lanczos, 0.06}, {17, 41, 7, 16, Window::lanczos, 0.1},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::to_string(c.w) + "x" + std::to_string(c.h) + " taps " + std::to_string(c.taps) + " phases " +
                 std::to_string(c.phases));
    const FineResampler r(barrel(c.w, c.h, c.k, 16), make_fir_bank(c.taps, c.phases, c.win), ResamplerConfig{64});
    ASSERT_TRUE(r.simd());
    each([&] {
      expect_rows_identical(r, 3, unsigned(c.taps * 1000 + c.phases));
      expect_rows_identical(r, 1, unsigned(c.taps * 1000 + c.phases + 1));
    });
  }
}

TEST_F(EveryTarget, BanksOfUnequalGainsSaturateLikeTheReference) {
  // Phases of different sums (the per-phase bias is gathered, not broadcast), gains above 1
  // and negative taps large enough to clamp at both ends.
  FirBank b = make_fir_bank(7, 16);
  for (int p = 0; p < b.phases; ++p)
    for (int k = 0; k < b.taps; ++k) {
      std::int32_t& c = b.coeffs[std::size_t(p * b.taps + k)];
      c = p % 3 == 0 ? c * 3 / 2 : (p % 3 == 1 ? -c : c);
    }
  // And another coefficient format: Q1.12 (the rounding constant and the shift move).
  FirBank q12 = make_fir_bank(11, 8);
  q12.frac_bits = 12;
  for (std::int32_t& c : q12.coeffs) c /= 4;
  for (const FirBank& bank : {b, q12}) {
    const FineResampler r(barrel(123, 40, 0.05, 32), bank, ResamplerConfig{40});
    ASSERT_TRUE(r.simd());
    each([&] {
      expect_rows_identical(r, 3, 7);
      expect_rows_identical(r, 1, 8);
    });
  }
}

TEST(FineResamplerSimd, CoefficientsBeyondInt16UseTheReference) {
  FirBank b = make_fir_bank(3, 4);
  b.coeffs[0] = -16384;  // phase 0: a tap beyond int16 (the 32-bit accumulator still fits)
  b.coeffs[1] = 32768;
  b.coeffs[2] = 0;
  const FineResampler r(barrel(50, 20, 0.03, 16), b);
  EXPECT_FALSE(r.simd());
  expect_rows_identical(r, 3, 9);
}

TEST_F(EveryTarget, ConversionsEqualTheReference) {
  std::mt19937 rng(11);
  each([&] {
    for (std::size_t n : {0u, 1u, 7u, 15u, 31u, 33u, 63u, 64u, 65u, 127u, 1000u, 3840u}) {
      const std::vector<std::uint16_t> s = random_samples(n, rng);
      std::vector<std::uint8_t> a(n), b(n);
      narrow_16_to_8(s.data(), a.data(), n);
      narrow_16_to_8_reference(s.data(), b.data(), n);
      ASSERT_EQ(a, b) << "narrow, n = " << n;
      std::vector<std::uint16_t> c(n), d(n);
      widen_8_to_16(a.data(), c.data(), n);
      widen_8_to_16_reference(a.data(), d.data(), n);
      ASSERT_EQ(c, d) << "widen, n = " << n;
    }
    // Every 16-bit value through narrow (the rounding edge at 65408 included).
    std::vector<std::uint16_t> all(65536);
    for (int i = 0; i < 65536; ++i) all[std::size_t(i)] = std::uint16_t(i);
    std::vector<std::uint8_t> a(all.size()), b(all.size());
    narrow_16_to_8(all.data(), a.data(), all.size());
    narrow_16_to_8_reference(all.data(), b.data(), all.size());
    ASSERT_EQ(a, b);
  });
}
