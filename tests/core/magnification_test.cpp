#include <gtest/gtest.h>

#include <cmath>

#include "core/magnification.h"

using namespace lensvp::core;

TEST(Magnification, ExactSolvesTheModel) {
  for (double s : {-0.14, -0.05, 0.0, 0.1, 0.5, 1.0, 2.0, 3.9}) {
    const double m = magnification_exact(s);
    EXPECT_NEAR(m, 1.0 / (1.0 + s * m * m), 1e-15) << "s=" << s;
  }
}

TEST(Magnification, KnownValues) {
  EXPECT_DOUBLE_EQ(magnification_exact(0.0), 1.0);
  // s = 1: M^3 + M - 1 = 0, the real root is 0.6823278038280193...
  EXPECT_NEAR(magnification_exact(1.0), 0.6823278038280193, 1e-15);
  // s = 2: 2M^3 + M - 1 = 0 -> M = 0.5897545123014...
  EXPECT_NEAR(magnification_exact(2.0), 0.5897545123014, 1e-12);
}

TEST(Magnification, RefusesOutsideConvergenceRange) {
  EXPECT_THROW(magnification_exact(4.0), RangeError);
  EXPECT_THROW(magnification_exact(-4.0 / 27.0), RangeError);
  EXPECT_THROW(magnification_exact(10.0), RangeError);
  EXPECT_THROW(magnification_exact(std::nan("")), RangeError);
  try {
    magnification_exact(5.0);
  } catch (const RangeError& e) {
    EXPECT_NE(std::string(e.what()).find("(-4/27, 4)"), std::string::npos) << e.what();
  }
}

TEST(MagnificationLut, StoredWordsAreMWithoutTheLeadingOne) {
  const MagnificationLut lut;
  EXPECT_EQ(lut.stored(0), 0xFFFF);  // M(0) = 1 exactly
  EXPECT_EQ(lut.lookup(0), 1u << 17);
  for (int i = 1; i < MagnificationLut::kEntries; ++i) {
    const double m = magnification_exact(i / 256.0);
    EXPECT_NEAR(MagnificationLut::stored_value(lut.stored(i)), m, 0.5 / (1 << 17) + 1e-12) << i;
    EXPECT_LT(lut.stored(i), lut.stored(i - 1)) << "M decreases with k r^2";
  }
}

TEST(MagnificationLut, WorstCaseAccuracyIsAtLeast15Bits) {
  const MagnificationLut lut;
  const auto acc = lut.accuracy();
  EXPECT_GE(acc.bits, 15.0) << "worst error " << acc.worst_abs_error << " at s=" << acc.worst_input;
  EXPECT_LT(acc.worst_input, kKR2One);
}

TEST(MagnificationLut, InterpolatesBetweenEntries) {
  const MagnificationLut lut;
  // On an entry the lookup returns the entry (plus the implicit leading 1).
  EXPECT_EQ(lut.lookup(10 << 8), (1u << 16) + 1 + lut.stored(10));
  // Half way: the mean, floored.
  const int lo = lut.stored(10), hi = lut.stored(11);
  EXPECT_EQ(lut.lookup((10 << 8) + 128), static_cast<MagQ17>((1 << 16) + 1 + lo + ((hi - lo) * 128 >> 8)));
}

TEST(MagnificationLut, RefusesInputAtOrBeyondOne) {
  const MagnificationLut lut;
  EXPECT_NO_THROW(lut.lookup(kKR2One - 1));
  EXPECT_THROW(lut.lookup(kKR2One), RangeError);
}
