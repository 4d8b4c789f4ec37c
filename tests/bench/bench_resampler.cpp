// The fine resampler (Přibyl-Zemčík mesh + separable 7-tap FIR bank) against cv::remap on the
// same mapping, one core, 1280x720, the hd720 platform's default lens.
//   build/bench_resampler            (items_per_second = output pixels per second)
// rows/<unit>/<target>/<image>: the row units (both, vertical alone, horizontal alone) on each
// SIMD target compiled here, beside the scalar reference.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/correction.h"
#include "resampler_core/fine_resampler.h"
#include "resampler_core/fine_resampler_simd.h"

#include <string>
#include <utility>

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
// three interleaved channels in one call.  units: which of the two units run, SIMD (the
// dispatch's target, or the one forced) or the scalar reference.
enum Units { both, vertical, horizontal };
void rows_bench(benchmark::State& state, int channels, Units units, bool reference, std::int64_t target) {
  simd::force_target(target);
  cv::Mat in16;
  input(channels).convertTo(in16, CV_16U, 256.0);
  const FineResampler& r = resampler();
  std::vector<const std::uint16_t*> rows(std::size_t(in16.rows));
  for (int y = 0; y < in16.rows; ++y) rows[std::size_t(y)] = in16.ptr<std::uint16_t>(y);
  std::vector<std::uint16_t> vert(in16.total() / in16.rows * channels), out(vert.size());
  r.vertical_row(in16.rows / 2, rows.data() + r.input_rows(in16.rows / 2).first, vert.data(), channels);
  for (auto _ : state) {
    for (int y = 0; y < r.height(); ++y) {
      const std::uint16_t* const* win = rows.data() + r.input_rows(y).first;
      if (units != horizontal) {
        if (reference)
          r.vertical_row_reference(y, win, vert.data(), channels);
        else
          r.vertical_row(y, win, vert.data(), channels);
      }
      if (units != vertical) {
        if (reference)
          r.horizontal_row_reference(y, vert.data(), out.data(), channels);
        else
          r.horizontal_row(y, vert.data(), out.data(), channels);
      }
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::DoNotOptimize(vert.data());
  }
  state.SetItemsProcessed(state.iterations() * in16.total());
  state.SetLabel(reference ? "scalar" : simd::dispatched_target());
  simd::force_target(0);
}
void fine_rows(benchmark::State& state, int channels) { rows_bench(state, channels, both, false, 0); }

// The 8/16-bit conversions on one 720p RGB frame's samples.
void conversions(benchmark::State& state, bool reference) {
  const cv::Mat in = input(3);
  const std::size_t n = in.total() * 3;
  std::vector<std::uint16_t> s16(n);
  std::vector<std::uint8_t> s8(n);
  for (auto _ : state) {
    if (reference) {
      widen_8_to_16_reference(in.data, s16.data(), n);
      narrow_16_to_8_reference(s16.data(), s8.data(), n);
    } else {
      widen_8_to_16(in.data, s16.data(), n);
      narrow_16_to_8(s16.data(), s8.data(), n);
    }
    benchmark::DoNotOptimize(s8.data());
  }
  state.SetItemsProcessed(state.iterations() * in.total());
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
BENCHMARK_CAPTURE(rows_bench, scalar_hd720_rgb16_interleaved, 3, both, true, 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(rows_bench, scalar_hd720_grey16, 1, both, true, 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(conversions, simd_hd720_rgb, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(conversions, scalar_hd720_rgb, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(opencv_remap, lanczos4_hd720_rgb, 3, cv::INTER_LANCZOS4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(opencv_remap, lanczos4_hd720_grey, 1, cv::INTER_LANCZOS4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(opencv_remap, linear_hd720_rgb, 3, cv::INTER_LINEAR)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(opencv_remap, linear_hd720_grey, 1, cv::INTER_LINEAR)->Unit(benchmark::kMillisecond);

// Per unit and per compiled target, beside the scalar reference: rows/<unit>/<target>/<image>.
int main(int argc, char** argv) {
  const std::pair<const char*, Units> unit_names[] = {{"both", both}, {"vertical", vertical}, {"horizontal", horizontal}};
  for (const auto& [uname, u] : unit_names)
    for (int channels : {3, 1}) {
      const std::string image = channels == 3 ? "hd720_rgb16" : "hd720_grey16";
      for (std::int64_t t : simd::targets())
        benchmark::RegisterBenchmark(("rows/" + std::string(uname) + "/" + simd::target_name(t) + "/" + image).c_str(),
                                     [=](benchmark::State& s) { rows_bench(s, channels, u, false, t); })
            ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("rows/" + std::string(uname) + "/scalar_reference/" + image).c_str(),
                                   [=](benchmark::State& s) { rows_bench(s, channels, u, true, 0); })
          ->Unit(benchmark::kMillisecond);
    }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
