#include "resampler_core/spectral.h"

#include <algorithm>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "resampler_core/fine_resampler.h"

namespace lensvp::resampler {

namespace {

// Mean power of the non-DC spectrum: sum_{(u,v) != 0} |F(u,v)|^2 / (W·H)^2.
double ac_energy(const cv::Mat& img) {
  if (img.channels() != 1 || img.empty())
    throw std::invalid_argument("spectral energy: a non-empty single-channel image is needed");
  cv::Mat f, spec;
  img.convertTo(f, CV_64F);
  cv::dft(f, spec, cv::DFT_COMPLEX_OUTPUT);
  double sum = 0;
  for (int v = 0; v < spec.rows; ++v) {
    const cv::Vec2d* row = spec.ptr<cv::Vec2d>(v);
    for (int u = 0; u < spec.cols; ++u)
      if (u != 0 || v != 0) sum += row[u][0] * row[u][0] + row[u][1] * row[u][1];
  }
  const double n = double(img.total());
  return sum / (n * n);
}

}  // namespace

double spectral_energy_ratio(const cv::Mat& resampled, const cv::Mat& source) {
  const double src = ac_energy(source);
  if (src <= 0) throw std::invalid_argument("spectral energy: the source image is flat (no energy outside DC)");
  return ac_energy(resampled) / src;
}

cv::Mat lines_image(int width, int height) {
  cv::Mat img(height, width, CV_8UC1);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) img.at<std::uint8_t>(y, x) = (x % 16 < 4 || y % 16 < 4) ? 240 : 16;
  return img;
}

cv::Mat photo_image(int width, int height, std::uint32_t seed, const cv::Mat& map_x, const cv::Mat& map_y) {
  // The 1/f amplitude spectrum of natural images puts equal energy in every octave: equal
  // amplitudes at log-uniform frequencies from 1/128 to 1/2.5 cycles/px.
  struct Wave {
    double fx, fy, phase, amp;
  };
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<Wave> waves;
  const int n = 160;
  double total = 0;
  for (int i = 0; i < n; ++i) {
    const double f = std::exp(std::log(1.0 / 128) + (std::log(1.0 / 2.5) - std::log(1.0 / 128)) * uni(rng));
    const double theta = 2 * M_PI * uni(rng);
    waves.push_back({f * std::cos(theta), f * std::sin(theta), 2 * M_PI * uni(rng), 1.0});
    total += waves.back().amp;
  }
  const bool mapped = !map_x.empty();
  if (mapped && (map_x.size() != cv::Size(width, height) || map_y.size() != map_x.size() || map_x.type() != CV_32F ||
                 map_y.type() != CV_32F))
    throw std::invalid_argument("photo_image: maps must be CV_32F of the image size");
  cv::Mat img(height, width, CV_8UC1);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double px = mapped ? map_x.at<float>(y, x) : x, py = mapped ? map_y.at<float>(y, x) : y;
      double v = 0;
      for (const Wave& w : waves) v += w.amp * std::cos(2 * M_PI * (w.fx * px + w.fy * py) + w.phase);
      img.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(128 + 700 * v / total);
    }
  return img;
}

namespace {

// The exact mapping as cv::remap maps (input position of each output pixel).
void remap_maps(const ExactMap& e, int width, int height, cv::Mat& mx, cv::Mat& my) {
  mx.create(height, width, CV_32F);
  my.create(height, width, CV_32F);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::size_t i = std::size_t(y) * e.width + x;
      mx.at<float>(y, x) = float(x + e.dx[i]);
      my.at<float>(y, x) = float(y + e.dy[i]);
    }
}

EnergyComparison compare(const char* name, const cv::Mat& source, const ExactMap& exact, int square,
                         double paper_fir, double paper_bilinear, const FirBank& bank) {
  const int w = source.cols, h = source.rows;
  // A line buffer for any bank (the measure is the filter's; 7 taps fit the paper's 31 lines).
  const FineResampler fir(mesh_from_map(exact, w, h, square), bank,
                          ResamplerConfig{std::max(ResamplerConfig{}.line_buffer_lines, 2 * 12 + bank.taps)});
  cv::Mat mx, my, bil;
  remap_maps(exact, w, h, mx, my);
  cv::remap(source, bil, mx, my, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return {name, w, h, spectral_energy_ratio(fir.process(source), source), spectral_energy_ratio(bil, source),
          paper_fir, paper_bilinear};
}

}  // namespace

EnergyComparison lines_comparison(const FirBank& bank) {
  // Scale 1.05 about the centre: input = c + (output - c) / 1.05.  On 256 x 256 the
  // displacement stays below 6.1 px (inside the 31-line buffer).
  const int w = 256, h = 256, sq = 64;
  const double s = 1.05, cx = (w - 1) / 2.0, cy = (h - 1) / 2.0;
  ExactMap e;
  e.width = w + sq;  // reaches the last node
  e.height = h + sq;
  for (int y = 0; y < e.height; ++y)
    for (int x = 0; x < e.width; ++x) {
      e.dx.push_back((x - cx) / s + cx - x);
      e.dy.push_back((y - cy) / s + cy - y);
    }
  return compare("lines at scale 1.05", lines_image(w, h), e, sq, 0.9177, 0.8896, bank);
}

EnergyComparison barrel_comparison(const FirBank& bank) {
  // The pattern is what a barrel lens (k = 0.1, 320 x 240: at most 10 px vertical
  // displacement) shows: sampled directly at the distorted positions, so the source has no
  // interpolation of its own.  Then corrected.
  core::CorrectionConfig cfg;
  cfg.width = 320;
  cfg.height = 240;
  cfg.k = 0.1;
  const int sq = 64;
  const ExactMap e = exact_barrel_map(cfg, ((cfg.width + sq - 1) / sq) * sq + 1, ((cfg.height + sq - 1) / sq) * sq + 1);
  cv::Mat sx(cfg.height, cfg.width, CV_32F), sy(cfg.height, cfg.width, CV_32F);
  const double cx = (cfg.width - 1) / 2.0, cy = (cfg.height - 1) / 2.0;
  const double r2 = (double(cfg.width) * cfg.width + double(cfg.height) * cfg.height) / 4.0;
  for (int y = 0; y < cfg.height; ++y)
    for (int x = 0; x < cfg.width; ++x) {
      // Forward lens model r_u = r_d (1 + k r_d^2): the scene point at input (distorted) pixel (x, y).
      const double xd = x - cx, yd = y - cy, g = 1 + cfg.k * (xd * xd + yd * yd) / r2;
      sx.at<float>(y, x) = float(cx + xd * g);
      sy.at<float>(y, x) = float(cy + yd * g);
    }
  return compare("photographic pattern, barrel correction", photo_image(cfg.width, cfg.height, 2010, sx, sy), e, sq,
                 0.9845, 0.9032, bank);
}

}  // namespace lensvp::resampler
