// The paper's quality measure and its two test images (Přibyl & Zemčík 2010, §5).
#pragma once

#include "resampler_core/fir_bank.h"

#include <cstdint>

#include <opencv2/core.hpp>

namespace lensvp::resampler {

// Energy of the power spectrum of `resampled` over that of `source` (single channel, any depth,
// same size or not): sum over all DFT bins but DC of |F(u,v)|^2, each image divided by its pixel
// count (mean power, so sizes may differ).  DC is left out: it is the mean brightness, which
// any filter of DC gain 1 keeps, and would swamp the detail the measure is about.
double spectral_energy_ratio(const cv::Mat& resampled, const cv::Mat& source);

// Synthetic lines: a grid of 4-px lines (period 16 px) at levels 16 / 240, CV_8UC1.
cv::Mat lines_image(int width = 256, int height = 256);
// A photographic-like texture: sum of sinusoids with 1/f amplitude, random directions and
// phases (deterministic seed), sampled at `map` positions if given (x, y per output pixel).
cv::Mat photo_image(int width, int height, std::uint32_t seed = 2010, const cv::Mat& map_x = cv::Mat(),
                    const cv::Mat& map_y = cv::Mat());

struct EnergyComparison {
  const char* name;
  int width, height;
  double fir_ratio, bilinear_ratio;        // measured, 0..1
  double paper_fir, paper_bilinear;        // the paper's figures, 0..1
};
// Lines resampled at scale 1.05 about the centre; the photographic pattern captured through a
// barrel lens and corrected.  FIR: FineResampler on the mesh; bilinear: cv::remap INTER_LINEAR
// on the exact mapping.  bank: the FIR bank (default: the paper's 7-tap Lanczos, 16 phases).
EnergyComparison lines_comparison(const FirBank& bank = make_fir_bank());
EnergyComparison barrel_comparison(const FirBank& bank = make_fir_bank());

}  // namespace lensvp::resampler
