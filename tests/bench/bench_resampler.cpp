// The fine resampler (Přibyl-Zemčík mesh + separable 7-tap FIR bank) against cv::remap on the
// same mapping, one core, 1280x720, the hd720 platform's default lens.
//   build/bench_resampler            (items_per_second = output pixels per second)
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/correction.h"
#include "resampler_core/fine_resampler.h"

using namespace lensvp;
using namespace lensvp::resampler;

namespace {

cv::Mat input(int channels) {
  const cv::Mat rgb = core::test_pattern(kDefaultWidth, kDefaultHeight, 3);
  if (channels == 3) return rgb;
  cv::Mat grey;
  cv::cvtColor(rgb, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

const FineResampler& resampler() {
  static const FineResampler r(mesh_from_barrel(default_lens(), kDefaultSquare), make_fir_bank());
  return r;
}

void fine_process(benchmark::State& state, int channels) {
  const cv::Mat in = input(channels);
  const FineResampler& r = resampler();
  for (auto _ : state) benchmark::DoNotOptimize(r.process(in).data);
  state.SetItemsProcessed(state.iterations() * in.total());
}

// The row units alone on 16-bit samples (what the platform calls per line): one plane, or
// three interleaved channels in one call.
void fine_rows(benchmark::State& state, int channels) {
  cv::Mat in16;
  input(channels).convertTo(in16, CV_16U, 256.0);
  const FineResampler& r = resampler();
  std::vector<const std::uint16_t*> rows(std::size_t(in16.rows));
  for (int y = 0; y < in16.rows; ++y) rows[std::size_t(y)] = in16.ptr<std::uint16_t>(y);
  std::vector<std::uint16_t> vert(in16.total() / in16.rows * channels), out(vert.size());
  for (auto _ : state) {
    for (int y = 0; y < r.height(); ++y) {
      r.vertical_row(y, rows.data() + r.input_rows(y).first, vert.data(), channels);
      r.horizontal_row(y, vert.data(), out.data(), channels);
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * in16.total());
}

void opencv_remap(benchmark::State& state, int channels, int interpolation) {
  cv::setNumThreads(1);
  const cv::Mat in = input(channels);
  const ExactMap e = exact_barrel_map(default_lens(), kDefaultWidth, kDefaultHeight);
  cv::Mat mx(in.size(), CV_32F), my(in.size(), CV_32F), m1, m2, out;
  for (int y = 0; y < in.rows; ++y)
    for (int x = 0; x < in.cols; ++x) {
      mx.at<float>(y, x) = float(x + e.dx[std::size_t(y) * in.cols + x]);
      my.at<float>(y, x) = float(y + e.dy[std::size_t(y) * in.cols + x]);
    }
  cv::convertMaps(mx, my, m1, m2, CV_16SC2);  // OpenCV's fast fixed-point maps
  for (auto _ : state) {
    cv::remap(in, out, m1, m2, interpolation, cv::BORDER_REPLICATE);
    benchmark::DoNotOptimize(out.data);
  }
  state.SetItemsProcessed(state.iterations() * in.total());
}

}  // namespace

BENCHMARK_CAPTURE(fine_process, hd720_rgb, 3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(fine_process, hd720_grey, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(fine_rows, hd720_rgb16_interleaved, 3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(fine_rows, hd720_grey16, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(opencv_remap, lanczos4_hd720_rgb, 3, cv::INTER_LANCZOS4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(opencv_remap, lanczos4_hd720_grey, 1, cv::INTER_LANCZOS4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(opencv_remap, linear_hd720_rgb, 3, cv::INTER_LINEAR)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(opencv_remap, linear_hd720_grey, 1, cv::INTER_LINEAR)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
