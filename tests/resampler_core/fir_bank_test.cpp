// The FIR bank: DC gain exactly 1, mirrored phases, the design it stands for.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "resampler_core/fir_bank.h"

using namespace lensvp::resampler;

namespace {

struct BankCase {
  int taps, phases;
  Window w;
};

const BankCase kCases[] = {{7, 16, Window::lanczos}, {5, 16, Window::lanczos}, {6, 16, Window::lanczos},
                           {8, 32, Window::lanczos}, {9, 8, Window::hann},     {4, 64, Window::blackman},
                           {3, 16, Window::lanczos}, {2, 4, Window::hann}};

}  // namespace

TEST(FirBank, EveryPhaseHasDcGainExactlyOne) {
  for (const BankCase& c : kCases) {
    const FirBank b = make_fir_bank(c.taps, c.phases, c.w);
    ASSERT_EQ(b.coeffs.size(), std::size_t(c.taps * c.phases));
    for (int p = 0; p < b.phases; ++p)
      EXPECT_EQ(std::accumulate(b.phase(p), b.phase(p) + b.taps, 0), 1 << b.frac_bits)
          << c.taps << " taps, phase " << p << " of " << c.phases;
  }
}

TEST(FirBank, SymmetricPhasesMirrorEachOther) {
  for (const BankCase& c : kCases) {
    const FirBank b = make_fir_bank(c.taps, c.phases, c.w);
    const int T = b.taps, P = b.phases;
    for (int p = 1; 2 * p < P; ++p)
      for (int k = 0; k < T; ++k)
        EXPECT_EQ(b.phase(P - p)[k], b.phase(p)[T - 1 - k]) << T << " taps, phases " << p << " and " << P - p;
    // Phase 0 is symmetric about offset 0, the half-sample phase about offset 1/2.
    const int c0 = -b.first_tap(0), ch = -b.first_tap(P / 2);
    for (int k = 1; c0 - k >= 0 && c0 + k < T; ++k) EXPECT_EQ(b.phase(0)[c0 - k], b.phase(0)[c0 + k]);
    for (int k = 0; ch - k >= 0 && ch + 1 + k < T; ++k) EXPECT_EQ(b.phase(P / 2)[ch - k], b.phase(P / 2)[ch + 1 + k]);
  }
}

TEST(FirBank, PhaseZeroIsTheIdentityAndPhasesFollowTheLanczosKernel) {
  const FirBank b = make_fir_bank();
  EXPECT_EQ(b.taps, 7);
  EXPECT_EQ(b.phases, 16);
  EXPECT_EQ(b.frac_bits, 14);
  for (int k = 0; k < 7; ++k) EXPECT_EQ(b.phase(0)[k], k == 3 ? 1 << 14 : 0);
  auto sinc = [](double x) { return x == 0 ? 1.0 : std::sin(M_PI * x) / (M_PI * x); };
  for (int p = 0; p < 16; ++p) {
    double ref[7], sum = 0;
    for (int k = 0; k < 7; ++k) {
      const double x = b.first_tap(p) + k - p / 16.0;
      ref[k] = std::abs(x) < 3.5 ? sinc(x) * sinc(x / 3.5) : 0.0;
      sum += ref[k];
    }
    for (int k = 0; k < 7; ++k) EXPECT_NEAR(b.phase(p)[k], ref[k] / sum * 16384, 3.0) << p << "," << k;
  }
  // Odd taps: the window follows the nearest sample.
  EXPECT_EQ(b.first_tap(8), -3);
  EXPECT_EQ(b.first_tap(9), -2);
}

TEST(FirBank, BadParametersAreRefused) {
  EXPECT_THROW(make_fir_bank(1, 16), std::invalid_argument);
  EXPECT_THROW(make_fir_bank(17, 16), std::invalid_argument);
  EXPECT_THROW(make_fir_bank(7, 1), std::invalid_argument);
  EXPECT_THROW(make_fir_bank(7, 257), std::invalid_argument);
  EXPECT_THROW(window_from_string("kaiser"), std::invalid_argument);
  EXPECT_EQ(window_from_string("hann"), Window::hann);
  FirBank b = make_fir_bank();
  b.coeffs[3] = 1 << 16;  // sum |c| * 65535 overflows 32 bits
  EXPECT_THROW(check_bank(b), std::invalid_argument);
}
