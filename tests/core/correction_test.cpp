#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/correction.h"

using namespace lensvp::core;

namespace {
const MagnificationLut& lut() {
  static const MagnificationLut l;
  return l;
}

// A smooth grid (lines blurred to a few pixels), which bilinear resampling keeps well.
cv::Mat grid(int w, int h) {
  cv::Mat g(h, w, CV_8UC1, cv::Scalar(30));
  for (int x = 8; x < w; x += 32) cv::line(g, {x, 0}, {x, h - 1}, cv::Scalar(220), 3, cv::LINE_AA);
  for (int y = 8; y < h; y += 32) cv::line(g, {0, y}, {w - 1, y}, cv::Scalar(220), 3, cv::LINE_AA);
  cv::GaussianBlur(g, g, {0, 0}, 1.5);
  return g;
}
}  // namespace

TEST(Correction, UndoesASyntheticBarrelDistortion) {
  const cv::Mat straight = grid(640, 480);
  CorrectionConfig cfg;
  cfg.k = 0.3;
  const cv::Mat bent = barrel_distort(straight, cfg);
  ASSERT_LT(compare(bent, straight).psnr_db, 20.0) << "the distortion is visible";
  const auto fixed = correct_image(bent, cfg, InterpVariant::cache1, lut());
  // Within 32 dB of the undistorted grid (bilinear twice over a sharp-ish pattern).
  EXPECT_GT(compare(fixed.image, straight).psnr_db, 32.0);
  const auto fixed2 = correct_image(bent, cfg, InterpVariant::cache2, lut());
  EXPECT_GT(compare(fixed2.image, straight).psnr_db, 32.0);
}

TEST(Correction, CoreAgreesWithOpenCvFloatRemap) {
  const cv::Mat img = test_pattern(640, 480, 3);
  CorrectionConfig cfg;
  cfg.k = 0.25;
  const cv::Mat ref = reference_remap(img, cfg);
  for (auto v : {InterpVariant::four, InterpVariant::cache1, InterpVariant::cache2}) {
    const auto got = correct_image(img, cfg, v, lut());
    const Quality q = compare(got.image, ref);
    EXPECT_GT(q.psnr_db, 38.0) << to_string(v);
  }
  // The four-point core differs from float only by fixed-point rounding.
  EXPECT_LE(compare(correct_image(img, cfg, InterpVariant::four, lut()).image, ref).max_abs_error, 8);
}

TEST(Correction, DeterministicAndSizeFollowsInput) {
  const cv::Mat img = test_pattern(200, 120, 1);
  CorrectionConfig cfg;  // width/height come from the image
  const auto a = correct_image(img, cfg, InterpVariant::cache1, lut());
  const auto b = correct_image(img, cfg, InterpVariant::cache1, lut());
  EXPECT_EQ(a.image.size(), img.size());
  EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0.0);
}

TEST(Correction, RejectsUnsupportedImages) {
  CorrectionConfig cfg;
  EXPECT_THROW(correct_image(cv::Mat(), cfg, InterpVariant::cache1, lut()), std::invalid_argument);
  EXPECT_THROW(correct_image(cv::Mat(10, 10, CV_16UC1), cfg, InterpVariant::cache1, lut()), std::invalid_argument);
  EXPECT_THROW(interp_variant_from_string("bicubic"), std::invalid_argument);
}

TEST(Correction, TestPatternMarkerMovesInsideTheCaptureWindow) {
  // rc100 captures the centre 640x480 of the PAL 720x576 frame: consecutive frames must differ there.
  const cv::Rect window((720 - 640) / 2, (576 - 480) / 2, 640, 480);
  for (int n = 0; n < 120; ++n) {
    const cv::Mat a = test_pattern(720, 576, 3, n)(window), b = test_pattern(720, 576, 3, n + 1)(window);
    EXPECT_GT(cv::norm(a, b, cv::NORM_L1), 0.0) << "frames " << n << " and " << n + 1 << " look the same";
  }
}
