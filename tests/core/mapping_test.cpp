#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/mapping.h"

using namespace lensvp::core;

TEST(IncrementalSquare, EqualsDirectSquareOnA1280Line) {
  // Half-pixel units as the pipeline uses them, centre 639.5 -> a from -1279 in steps of 2.
  std::vector<std::int64_t> sq(1280);
  incremental_squares(-1279, 2, 1280, sq.data());
  for (int x = 0; x < 1280; ++x) {
    const std::int64_t a = 2 * x - 1279;
    ASSERT_EQ(sq[std::size_t(x)], a * a) << "x=" << x;
  }
  // Whole-pixel units, the paper's (x+1)^2 = x^2 + 2x + 1.
  incremental_squares(-640, 1, 1280, sq.data());
  for (int x = 0; x < 1280; ++x) ASSERT_EQ(sq[std::size_t(x)], std::int64_t(x - 640) * (x - 640)) << "x=" << x;
}

TEST(PipelineParams, CentreDefaultsToTheImageCentreInHalfPixels) {
  CorrectionConfig cfg;
  const PipelineParams p = make_pipeline_params(cfg);
  EXPECT_EQ(p.cx2, 639);
  EXPECT_EQ(p.cy2, 479);
  cfg.centre_x = 100.26;
  cfg.centre_y = 50.74;
  const PipelineParams q = make_pipeline_params(cfg);
  EXPECT_EQ(q.cx2, 201);  // rounded to the nearest half pixel
  EXPECT_EQ(q.cy2, 101);
}

TEST(PipelineParams, CornerNormalisationPutsOneAtTheCorner) {
  CorrectionConfig cfg;
  cfg.k = 0.5;
  const PipelineParams p = make_pipeline_params(cfg);
  // With a centred centre the farthest raster pixel (a corner) reaches k*r^2 just under k.
  EXPECT_NEAR(p.max_kr2_q16() / 65536.0, 0.5 * (639.0 * 639 + 479.0 * 479) / (640.0 * 640 + 480 * 480), 1e-4);
  cfg.norm = Normalisation::edge;
  const PipelineParams e = make_pipeline_params(cfg);
  EXPECT_GT(e.max_kr2_q16(), p.max_kr2_q16());  // corners beyond r = 1
}

TEST(PipelineParams, RefusesKOutsideTheTableWithTheLargestAllowedK) {
  CorrectionConfig cfg;
  cfg.k = 1.2;
  try {
    make_pipeline_params(cfg);
    FAIL() << "k = 1.2 must be refused";
  } catch (const RangeError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("k must be <="), std::string::npos) << msg;
  }
  cfg.k = -0.1;
  EXPECT_THROW(make_pipeline_params(cfg), RangeError);
  cfg.k = 65536.1;  // would wrap round the Q16.16 K register to 0.1
  EXPECT_THROW(make_pipeline_params(cfg), RangeError);
  cfg.k = 0.3;
  cfg.norm = Normalisation::edge;
  cfg.centre_x = 0;  // far corner now 2x as far: k r^2 > 1
  EXPECT_THROW(make_pipeline_params(cfg), RangeError);
}

TEST(PipelineParams, RefusesBadGeometry) {
  CorrectionConfig cfg;
  cfg.centre_x = 700;
  EXPECT_THROW(make_pipeline_params(cfg), std::invalid_argument);
  cfg = CorrectionConfig{};
  cfg.frac_bits = 0;
  EXPECT_THROW(make_pipeline_params(cfg), std::invalid_argument);
  cfg = CorrectionConfig{};
  cfg.width = 1;
  EXPECT_THROW(make_pipeline_params(cfg), std::invalid_argument);
}

TEST(DistortionPipeline, ZeroKIsTheIdentity) {
  CorrectionConfig cfg;
  cfg.k = 0;
  const MagnificationLut lut;
  const DistortionPipeline pipe(make_pipeline_params(cfg), lut.table().data());
  const auto coords = pipe.frame();
  for (int y = 0; y < cfg.height; ++y)
    for (int x = 0; x < cfg.width; ++x) {
      const Coord c = coords[std::size_t(y * cfg.width + x)];
      ASSERT_EQ(c.x, x << 8) << x << "," << y;
      ASSERT_EQ(c.y, y << 8) << x << "," << y;
    }
}

TEST(DistortionPipeline, MatchesTheFloatMappingToTheLutAccuracy) {
  CorrectionConfig cfg;
  cfg.k = 0.4;
  const MagnificationLut lut;
  const DistortionPipeline pipe(make_pipeline_params(cfg), lut.table().data());
  const auto coords = pipe.frame();
  std::vector<float> mx, my;
  float_mapping(cfg, mx, my);
  double worst = 0;
  for (std::size_t i = 0; i < coords.size(); ++i) {
    worst = std::max(worst, std::fabs(coords[i].x / 256.0 - mx[i]));
    worst = std::max(worst, std::fabs(coords[i].y / 256.0 - my[i]));
  }
  // 2^-8 px quantisation (floor) plus the LUT's M error times r (< 400 px).
  EXPECT_LT(worst, 1.0 / 256 + 400.0 * std::pow(2.0, -15)) << worst;
}

TEST(DistortionPipeline, StepsAreBelowOnePixel) {
  // The premise of the streaming interpolator: neighbouring outputs map < 1 px apart.
  CorrectionConfig cfg;
  cfg.k = 0.7;
  const MagnificationLut lut;
  const DistortionPipeline pipe(make_pipeline_params(cfg), lut.table().data());
  const auto c = pipe.frame();
  for (int y = 0; y < cfg.height; ++y)
    for (int x = 1; x < cfg.width; ++x) {
      const std::size_t i = std::size_t(y * cfg.width + x);
      ASSERT_LE(c[i].x - c[i - 1].x, 256);
      ASSERT_GE(c[i].x - c[i - 1].x, 0);
      ASSERT_LE(std::abs(c[i].y - c[i - 1].y), 256);
    }
}
