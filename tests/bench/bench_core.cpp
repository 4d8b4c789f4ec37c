// The streaming interpolator against cv::remap on the same mapping, one core.
//   build/bench_core            (items_per_second = output pixels per second)
// interp_* run frame after frame on one mapping, as the boards do: cache1's first frame runs
// the machine, the second also builds the frame plan, the rest are made from it (every
// benchmark run pays those two frames).  interp_*_machine runs the machine every frame
// (set_plan(false)): today's general loop, the plan's reference.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/correction.h"

using namespace lensvp::core;

namespace {

struct Setup {
  cv::Mat img;
  CorrectionConfig cfg;
  std::vector<Coord> coords;
  cv::Mat map_fixed, map_frac;  // OpenCV fixed-point maps (CV_16SC2 + CV_16UC1)
};

const MagnificationLut& lut() {
  static const MagnificationLut l;
  return l;
}

Setup make(int w, int h, int channels) {
  Setup s;
  s.img = test_pattern(w, h, channels);
  s.cfg.width = w;
  s.cfg.height = h;
  s.cfg.k = 0.3;
  const DistortionPipeline pipe(make_pipeline_params(s.cfg), lut().table().data());
  s.coords = pipe.frame();
  std::vector<float> mx, my;
  float_mapping(s.cfg, mx, my);
  cv::convertMaps(cv::Mat(h, w, CV_32F, mx.data()), cv::Mat(h, w, CV_32F, my.data()), s.map_fixed, s.map_frac,
                  CV_16SC2);
  return s;
}

// by_place: the frame of coordinates given to the plan by place and id (set_coordinate_frame),
// as the rc100 board does (its distortion unit keeps the mapping's coordinates); else every row
// is compared with the plan's copy.
template <int C>
void interp_frame(benchmark::State& state, InterpVariant v, int w, int h, bool plan = true, bool by_place = true) {
  const Setup s = make(w, h, C);
  Interpolator<C> it(v, w, h, s.cfg.frac_bits);
  it.set_plan(plan);
  MatReader<C> rd{&s.img};
  cv::Mat out(h, w, s.img.type());
  for (auto _ : state) {
    it.begin_frame();
    if (by_place) it.set_coordinate_frame(s.coords.data(), 1);
    it.prime(s.coords.data(), w, rd);
    for (int y = 0; y < h; ++y) it.scanline(s.coords.data() + std::size_t(y) * w, w, out.ptr<std::uint8_t>(y), rd);
    benchmark::DoNotOptimize(out.data);
  }
  state.SetItemsProcessed(state.iterations() * w * h);
}

template <int C>
void core_frame(benchmark::State& state, InterpVariant v, int w, int h) {
  const Setup s = make(w, h, C);
  for (auto _ : state) benchmark::DoNotOptimize(correct_image(s.img, s.cfg, v, lut()).image.data);
  state.SetItemsProcessed(state.iterations() * w * h);
}

// The 5-stage coordinate pipeline alone, every scanline of a frame.
void pipeline_frame(benchmark::State& state, int w, int h) {
  CorrectionConfig cfg;
  cfg.width = w;
  cfg.height = h;
  cfg.k = 0.3;
  const DistortionPipeline pipe(make_pipeline_params(cfg), lut().table().data());
  std::vector<Coord> line(static_cast<std::size_t>(w));
  for (auto _ : state) {
    for (int y = 0; y < h; ++y) pipe.scanline(y, line.data());
    benchmark::DoNotOptimize(line.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * w * h);
}

void opencv_remap(benchmark::State& state, int w, int h, int channels) {
  cv::setNumThreads(1);
  const Setup s = make(w, h, channels);
  cv::Mat out;
  for (auto _ : state) {
    cv::remap(s.img, out, s.map_fixed, s.map_frac, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    benchmark::DoNotOptimize(out.data);
  }
  state.SetItemsProcessed(state.iterations() * w * h);
}

void interp_grey(benchmark::State& st, InterpVariant v, int w, int h) { interp_frame<1>(st, v, w, h); }
void interp_rgb(benchmark::State& st, InterpVariant v, int w, int h) { interp_frame<3>(st, v, w, h); }
void interp_grey_machine(benchmark::State& st, InterpVariant v, int w, int h) { interp_frame<1>(st, v, w, h, false); }
void interp_grey_compared(benchmark::State& st, InterpVariant v, int w, int h) {
  interp_frame<1>(st, v, w, h, true, false);
}
void interp_rgb_compared(benchmark::State& st, InterpVariant v, int w, int h) { interp_frame<3>(st, v, w, h, true, false); }
void interp_rgb_machine(benchmark::State& st, InterpVariant v, int w, int h) { interp_frame<3>(st, v, w, h, false); }
void core_grey(benchmark::State& st, InterpVariant v, int w, int h) { core_frame<1>(st, v, w, h); }
void core_rgb(benchmark::State& st, InterpVariant v, int w, int h) { core_frame<3>(st, v, w, h); }

}  // namespace

BENCHMARK_CAPTURE(opencv_remap, vga_grey, 640, 480, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(interp_grey, cache1_vga_grey, InterpVariant::cache1, 640, 480)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(interp_grey_compared, cache1_vga_grey, InterpVariant::cache1, 640, 480)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(interp_grey_machine, cache1_vga_grey, InterpVariant::cache1, 640, 480)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(interp_grey, cache2_vga_grey, InterpVariant::cache2, 640, 480)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(interp_grey, four_vga_grey, InterpVariant::four, 640, 480)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(core_grey, pipeline_cache1_vga_grey, InterpVariant::cache1, 640, 480)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pipeline_frame, vga, 640, 480)->Unit(benchmark::kMillisecond);
// The RC100 board's own frames (VGA, colour): what the platform's speed is set against.
BENCHMARK_CAPTURE(opencv_remap, vga_rgb, 640, 480, 3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(interp_rgb, cache1_vga_rgb, InterpVariant::cache1, 640, 480)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(interp_rgb_compared, cache1_vga_rgb, InterpVariant::cache1, 640, 480)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(interp_rgb_machine, cache1_vga_rgb, InterpVariant::cache1, 640, 480)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(interp_rgb, cache2_vga_rgb, InterpVariant::cache2, 640, 480)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(core_rgb, pipeline_cache1_vga_rgb, InterpVariant::cache1, 640, 480)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(core_rgb, pipeline_cache2_vga_rgb, InterpVariant::cache2, 640, 480)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(opencv_remap, hd720_rgb, 1280, 720, 3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(interp_rgb, cache1_hd720_rgb, InterpVariant::cache1, 1280, 720)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(interp_rgb_compared, cache1_hd720_rgb, InterpVariant::cache1, 1280, 720)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(interp_rgb_machine, cache1_hd720_rgb, InterpVariant::cache1, 1280, 720)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(interp_rgb, cache2_hd720_rgb, InterpVariant::cache2, 1280, 720)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(core_rgb, pipeline_cache1_hd720_rgb, InterpVariant::cache1, 1280, 720)->Unit(benchmark::kMillisecond);

BENCHMARK_CAPTURE(pipeline_frame, hd720, 1280, 720)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
