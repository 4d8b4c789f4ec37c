// The fine resampler: its arithmetic as documented, identity and shifts, the line buffer,
// process() against the row units, channels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "core/mapping.h"
#include "resampler_core/fine_resampler.h"

using namespace lensvp;
using namespace lensvp::resampler;

namespace {

DisplacementMesh constant_mesh(int w, int h, double dx, double dy, int sq = 64) {
  const std::size_t n = std::size_t((w + sq - 1) / sq + 1) * std::size_t((h + sq - 1) / sq + 1);
  return mesh_from_nodes(w, h, sq, std::vector<double>(n, dx), std::vector<double>(n, dy));
}

DisplacementMesh barrel(int w, int h, double k, int sq = 64) {
  core::CorrectionConfig cfg;
  cfg.width = w;
  cfg.height = h;
  cfg.k = k;
  return mesh_from_barrel(cfg, sq);
}

cv::Mat random_image(int w, int h, int type, unsigned seed) {
  cv::Mat m(h, w, type);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, CV_MAT_DEPTH(type) == CV_8U ? 256 : 65536);
  return m;
}

// The documented arithmetic, written out per pixel with nothing precomputed: displacement by
// Algorithm 1, position split, FIR windows with replicated borders, round and clamp.
cv::Mat reference(const DisplacementMesh& m, const FirBank& b, const cv::Mat& in16) {
  const int w = m.width, h = m.height, T = b.taps;
  cv::Mat vert(h, w, CV_16UC1), out(h, w, CV_16UC1);
  std::vector<std::int32_t> d(static_cast<std::size_t>(w));
  auto filter = [&](int p, auto sample) {
    std::int64_t acc = 0;
    for (int k = 0; k < T; ++k) acc += std::int64_t(b.phase(p)[k]) * sample(k);
    return std::uint16_t(std::clamp<std::int64_t>((acc + (1 << 13)) >> 14, 0, 65535));
  };
  for (int y = 0; y < h; ++y) {
    displacement_row(m, Axis::y, y, d.data());
    for (int c = 0; c < w; ++c) {
      int ip, p;
      split_position(d[c], b.phases, ip, p);
      vert.at<std::uint16_t>(y, c) = filter(p, [&](int k) {
        return in16.at<std::uint16_t>(std::clamp(y + ip + b.first_tap(p) + k, 0, h - 1), c);
      });
    }
    displacement_row(m, Axis::x, y, d.data());
    for (int x = 0; x < w; ++x) {
      int ip, p;
      split_position(d[x], b.phases, ip, p);
      out.at<std::uint16_t>(y, x) = filter(p, [&](int k) {
        return vert.at<std::uint16_t>(y, std::clamp(x + ip + b.first_tap(p) + k, 0, w - 1));
      });
    }
  }
  return out;
}

bool identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

}  // namespace

TEST(FineResampler, PositionSplitRoundsToNearestPhaseAndCarries) {
  int ip, p;
  split_position(0, 16, ip, p);
  EXPECT_EQ(ip * 16 + p, 0);
  split_position((3 << 16) + (1 << 14), 16, ip, p);  // 3.25
  EXPECT_EQ(ip, 3);
  EXPECT_EQ(p, 4);
  split_position((3 << 16) + 65535 - 100, 16, ip, p);  // 3.998: rounds up to 4, phase 0
  EXPECT_EQ(ip, 4);
  EXPECT_EQ(p, 0);
  split_position(-(1 << 14), 16, ip, p);  // -0.25 = -1 + 12/16
  EXPECT_EQ(ip, -1);
  EXPECT_EQ(p, 12);
  split_position((1 << 11), 16, ip, p);  // exactly half a phase: rounds up
  EXPECT_EQ(p, 1);
}

TEST(FineResampler, FollowsTheDocumentedArithmeticBitForBit) {
  const DisplacementMesh m = barrel(320, 240, 0.1);
  const FirBank b = make_fir_bank();
  const cv::Mat in = random_image(320, 240, CV_16UC1, 1);  // full-range noise: overshoot is clamped
  const FineResampler r(m, b);
  const cv::Mat out = r.process(in);
  EXPECT_TRUE(identical(out, reference(m, b, in)));
  double lo, hi;
  cv::minMaxLoc(reference(m, b, in), &lo, &hi);
  EXPECT_EQ(lo, 0);  // the clamp is exercised
  EXPECT_EQ(hi, 65535);
  // Other banks: even taps and 32 phases (16-bit multiply paths), 9 taps (32-bit loops only).
  const FirBank b6 = make_fir_bank(6, 32, Window::hann), b9 = make_fir_bank(9, 16);
  EXPECT_TRUE(identical(FineResampler(m, b6).process(in), reference(m, b6, in)));
  EXPECT_TRUE(identical(FineResampler(m, b9, ResamplerConfig{33}).process(in), reference(m, b9, in)));
}

TEST(FineResampler, ZeroDisplacementIsTheIdentity) {
  const FineResampler r(constant_mesh(200, 150, 0, 0), make_fir_bank());
  for (int type : {CV_8UC1, CV_8UC3, CV_16UC1, CV_16UC3}) {
    const cv::Mat in = random_image(200, 150, type, 2);
    EXPECT_TRUE(identical(r.process(in), in)) << type;
  }
  EXPECT_EQ(r.lines_needed(), 7);
}

TEST(FineResampler, ConstantIntegerShiftIsAnExactShift) {
  const int w = 160, h = 120;
  const FineResampler r(constant_mesh(w, h, 3, -2), make_fir_bank());
  const cv::Mat in = random_image(w, h, CV_8UC3, 3);
  const cv::Mat out = r.process(in);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      ASSERT_EQ(out.at<cv::Vec3b>(y, x), in.at<cv::Vec3b>(std::clamp(y - 2, 0, h - 1), std::clamp(x + 3, 0, w - 1)))
          << x << "," << y;
}

TEST(FineResampler, SubPixelShiftOfASmoothSignalIsAccurate) {
  const int w = 256, h = 128;
  const double sx = 1.3125, sy = -0.4375;  // exact phases 5 and 9
  auto f = [](double x, double y) { return 32768 + 20000 * std::sin(2 * M_PI * x / 23.0) * std::cos(2 * M_PI * y / 17.0); };
  cv::Mat in(h, w, CV_16UC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) in.at<std::uint16_t>(y, x) = std::uint16_t(std::lround(f(x, y)));
  const cv::Mat out = FineResampler(constant_mesh(w, h, sx, sy), make_fir_bank()).process(in);
  // Bilinear on the same shift (cv::remap's 1/32 px positions hold these shifts exactly).
  cv::Mat mx(h, w, CV_32F), my(h, w, CV_32F), bil;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      mx.at<float>(y, x) = float(x + sx);
      my.at<float>(y, x) = float(y + sy);
    }
  cv::remap(in, bil, mx, my, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  double worst = 0, worst_bilinear = 0;
  for (int y = 8; y < h - 8; ++y)
    for (int x = 8; x < w - 8; ++x) {
      worst = std::max(worst, std::abs(out.at<std::uint16_t>(y, x) - f(x + sx, y + sy)));
      worst_bilinear = std::max(worst_bilinear, std::abs(bil.at<std::uint16_t>(y, x) - f(x + sx, y + sy)));
    }
  // The 7-tap Lanczos passband droops ~0.5 % a direction at these periods (17 and 23 px).
  EXPECT_LT(worst, 0.015 * 20000) << "worst error " << worst;
  EXPECT_LT(worst, 0.75 * worst_bilinear) << worst << " vs bilinear " << worst_bilinear;
}

TEST(FineResampler, LineBufferThatIsTooShortIsRefusedWithTheDepthNeeded) {
  const DisplacementMesh m = constant_mesh(128, 128, 0, 14.2);  // centre row 14 away: 2*14+7 = 35
  try {
    FineResampler r(m, make_fir_bank());
    FAIL() << "a 14 px vertical displacement fits no 31-line buffer";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("35 lines"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("holds 31"), std::string::npos) << e.what();
  }
  const FineResampler deep(m, make_fir_bank(), ResamplerConfig{35});
  EXPECT_EQ(deep.lines_needed(), 35);
  EXPECT_EQ(deep.max_row_reach(), 14);
  EXPECT_EQ(deep.input_rows(0), std::make_pair(11, 17));
  EXPECT_EQ(deep.input_rows(127), std::make_pair(127, 127));  // clamped to the image
}

TEST(FineResampler, DefaultLensNeedsAtMost31Lines) {
  const FineResampler r(mesh_from_barrel(default_lens(), kDefaultSquare), make_fir_bank());
  EXPECT_LE(r.lines_needed(), 31);
  EXPECT_EQ(r.lines_needed(), 2 * r.max_row_reach() + 7);
  for (int y = 0; y < r.height(); ++y) {
    const auto [first, last] = r.input_rows(y);
    EXPECT_LE(last - first + 1, r.lines_needed()) << y;
  }
}

// The horizontal window steps 0, 1 or 2 samples a pixel on the default lens (what the hd720
// unit's shift register takes), and a constant shift steps exactly 1 everywhere.
TEST(FineResampler, HorizontalWindowStepsFitTheShiftRegister) {
  const FineResampler lens(mesh_from_barrel(default_lens(), kDefaultSquare), make_fir_bank());
  const auto [lo, hi] = lens.horizontal_steps();
  EXPECT_GE(lo, 0);
  EXPECT_LE(hi, 2);
  EXPECT_LT(lo, hi);  // a barrel lens compresses and stretches: not every step is 1
  const int cols = (128 + 63) / 64 + 1, rows = (96 + 63) / 64 + 1;
  const FineResampler shift(mesh_from_nodes(128, 96, 64, std::vector<double>(std::size_t(cols * rows), 2.5),
                                            std::vector<double>(std::size_t(cols * rows), 0.0)),
                            make_fir_bank());
  EXPECT_EQ(shift.horizontal_steps(), std::make_pair(1, 1));
}

TEST(FineResampler, ProcessIsTheRowUnitsAssembledByHand) {
  const int w = 320, h = 240;
  const FineResampler r(barrel(w, h, 0.1), make_fir_bank());
  const cv::Mat in = random_image(w, h, CV_16UC1, 4);
  cv::Mat by_hand(h, w, CV_16UC1);
  std::vector<std::uint16_t> vert(static_cast<std::size_t>(w));
  for (int y = 0; y < h; ++y) {
    const auto [first, last] = r.input_rows(y);
    r.vertical_row(y, [&, first = first, last = last](int row) {
      EXPECT_GE(row, first);
      EXPECT_LE(row, last);
      return in.ptr<std::uint16_t>(row);
    }, vert.data());
    r.horizontal_row(y, vert.data(), by_hand.ptr<std::uint16_t>(y));
  }
  EXPECT_TRUE(identical(r.process(in), by_hand));
  // 8-bit frames: v << 8 in, (s + 128) >> 8 out.
  cv::Mat in8 = random_image(w, h, CV_8UC1, 5), in8_16, expect(h, w, CV_8UC1);
  in8.convertTo(in8_16, CV_16U, 256.0);
  const cv::Mat out16 = r.process(in8_16);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      expect.at<std::uint8_t>(y, x) = std::uint8_t(std::min(255, (out16.at<std::uint16_t>(y, x) + 128) >> 8));
  EXPECT_TRUE(identical(r.process(in8), expect));
}

TEST(FineResampler, RgbChannelsAreIndependent) {
  const int w = 320, h = 240;
  const FineResampler r(barrel(w, h, 0.1), make_fir_bank());
  for (int type : {CV_8UC3, CV_16UC3}) {
    const cv::Mat in = random_image(w, h, type, 6);
    std::vector<cv::Mat> planes, outs;
    cv::split(in, planes);
    for (const cv::Mat& p : planes) outs.push_back(r.process(p));
    cv::Mat merged;
    cv::merge(outs, merged);
    EXPECT_TRUE(identical(r.process(in), merged)) << type;
  }
}

TEST(FineResampler, InterleavedRowUnitsAssembledByHandAreProcess) {
  const int w = 320, h = 240;
  const FineResampler r(barrel(w, h, 0.1), make_fir_bank());
  const cv::Mat in = random_image(w, h, CV_16UC3, 7);
  std::vector<const std::uint16_t*> rows(static_cast<std::size_t>(h));
  for (int y = 0; y < h; ++y) rows[std::size_t(y)] = in.ptr<std::uint16_t>(y);
  cv::Mat by_rows(h, w, CV_16UC3);
  std::vector<std::uint16_t> vert(std::size_t(w) * 3);
  for (int y = 0; y < h; ++y) {
    r.vertical_row(y, rows.data() + r.input_rows(y).first, vert.data(), 3);
    r.horizontal_row(y, vert.data(), by_rows.ptr<std::uint16_t>(y), 3);
  }
  EXPECT_TRUE(identical(by_rows, r.process(in)));
}

TEST(FineResampler, BadFramesAreRefused) {
  const FineResampler r(constant_mesh(64, 64, 0, 0), make_fir_bank());
  EXPECT_THROW(r.process(cv::Mat(32, 64, CV_8UC1)), std::invalid_argument);
  EXPECT_THROW(r.process(cv::Mat(64, 64, CV_32FC1)), std::invalid_argument);
  EXPECT_THROW(r.process(cv::Mat(64, 64, CV_8UC4)), std::invalid_argument);
}
