// The paper's energy measure and its comparison: the FIR bank keeps more than bilinear.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "resampler_core/spectral.h"

using namespace lensvp::resampler;

TEST(Spectral, EnergyRatioIsOneForTheSameImageAndIgnoresTheMean) {
  const cv::Mat a = lines_image(128, 96);
  EXPECT_DOUBLE_EQ(spectral_energy_ratio(a, a), 1.0);
  cv::Mat brighter = a + 10;  // DC only
  EXPECT_NEAR(spectral_energy_ratio(brighter, a), 1.0, 1e-12);
  cv::Mat blurred;
  cv::GaussianBlur(a, blurred, {5, 5}, 1.0);
  EXPECT_LT(spectral_energy_ratio(blurred, a), 0.9);
  EXPECT_THROW(spectral_energy_ratio(a, cv::Mat(8, 8, CV_8UC1, cv::Scalar(7))), std::invalid_argument);
}

TEST(Spectral, FirKeepsMoreEnergyThanBilinearOnThePapersImages) {
  for (const EnergyComparison& c : {lines_comparison(), barrel_comparison()}) {
    EXPECT_GT(c.fir_ratio, c.bilinear_ratio + 0.03) << c.name;
    EXPECT_GT(c.fir_ratio, 0.9) << c.name;
    EXPECT_LT(c.fir_ratio, 1.02) << c.name;
    EXPECT_LT(c.bilinear_ratio, 0.95) << c.name;
  }
}

TEST(Spectral, PhotoPatternIsDeterministicAndTextured) {
  const cv::Mat a = photo_image(64, 48, 1), b = photo_image(64, 48, 1), c = photo_image(64, 48, 2);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0);
  cv::Scalar mean, sd;
  cv::meanStdDev(a, mean, sd);
  EXPECT_GT(sd[0], 20);
}
