#include <gtest/gtest.h>

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "hwy/targets.h"

#include "core/correction.h"

using namespace lensvp::core;

namespace {

// Runs one frame through an interpolator and keeps the per-pixel report.
template <int C>
struct Frame {
  cv::Mat out;
  std::vector<std::uint8_t> kinds;
  InterpCounters n;
};

template <int C>
Frame<C> run(const cv::Mat& img, double k, InterpVariant v) {
  CorrectionConfig cfg;
  cfg.width = img.cols;
  cfg.height = img.rows;
  cfg.k = k;
  static const MagnificationLut lut;
  const DistortionPipeline pipe(make_pipeline_params(cfg), lut.table().data());
  const auto coords = pipe.frame();
  Interpolator<C> it(v, img.cols, img.rows, cfg.frac_bits);
  MatReader<C> rd{&img};
  Frame<C> f;
  f.out.create(img.size(), img.type());
  f.kinds.resize(coords.size());
  it.begin_frame();
  it.prime(coords.data(), img.cols, rd);
  for (int y = 0; y < img.rows; ++y)
    it.scanline(coords.data() + std::size_t(y * img.cols), img.cols, f.out.template ptr<std::uint8_t>(y), rd,
                f.kinds.data() + std::size_t(y * img.cols));
  f.n = it.counters();
  return f;
}

// A busy image: every neighbourhood differs, so a wrong pixel cannot hide.
cv::Mat noise(int w, int h, int type) {
  cv::Mat m(h, w, type);
  cv::RNG rng(12345);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

}  // namespace

class OneRowCache : public ::testing::TestWithParam<double> {};

TEST_P(OneRowCache, BitIdenticalWhereAllFourPointsWereHad) {
  const double k = GetParam();
  const cv::Mat img = noise(640, 480, CV_8UC1);
  const auto ref = run<1>(img, k, InterpVariant::four);
  const auto got = run<1>(img, k, InterpVariant::cache1);
  std::size_t exact = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      if (got.kinds[std::size_t(y * img.cols + x)] != std::uint8_t(PixelKind::exact)) continue;
      ++exact;
      ASSERT_EQ(got.out.at<std::uint8_t>(y, x), ref.out.at<std::uint8_t>(y, x)) << "pixel " << x << "," << y;
    }
  // The one-bit y-offset aliases now and then (and the wrong pixel is carried on).
  EXPECT_GT(exact, img.total() * 90 / 100) << "almost every pixel has all four points";
  const auto three = std::count(got.kinds.begin(), got.kinds.end(), std::uint8_t(PixelKind::three_point));
  EXPECT_EQ(std::uint64_t(three), got.n.three_point_pixels);
}

TEST_P(OneRowCache, ExactlyOneFrameBufferReadPerOutputPixel) {
  const auto got = run<1>(noise(640, 480, CV_8UC1), GetParam(), InterpVariant::cache1);
  EXPECT_EQ(got.n.output_pixels, 640u * 480u);
  EXPECT_EQ(got.n.framestore_reads, got.n.output_pixels);
  EXPECT_EQ(got.n.cache_reads, got.n.output_pixels + 640u);  // + the priming pass
  EXPECT_EQ(got.n.blanking_reads, 4u * 480u);  // line-start neighbourhood, in h-blanking
  EXPECT_EQ(got.n.priming_reads, 4u + 640u);   // the first row sent twice
}

TEST_P(OneRowCache, ThreePointOnlyWhereThePreviousNeighbourhoodCannotHelp) {
  const auto got = run<1>(noise(640, 480, CV_8UC1), GetParam(), InterpVariant::cache1);
  // Scenario 1 (same neighbourhood) and the line start never need an estimate.
  EXPECT_EQ(got.n.three_point_by_scenario[1], 0u);
  EXPECT_EQ(got.n.three_point_by_scenario[kScenarioLineStart], 0u);
  EXPECT_EQ(got.n.scenario[kScenarioJump], 0u) << "steps stay below one pixel";
  std::uint64_t sum = 0;
  for (auto v : got.n.three_point_by_scenario) sum += v;
  EXPECT_EQ(sum, got.n.three_point_pixels);
  // In scenario 2 (move right) the cache supplies one right-column pixel and the read the
  // other: an estimate there only follows an estimated corner carried over.
  EXPECT_LT(got.n.three_point_by_scenario[2], got.n.scenario[2] / 1000 + 1);
  // Scenarios 5 and 6 (diagonal) have one pixel in common: always three-point, as the paper
  // says.  Scenario 3 (straight down) needs row yi+1 at both columns, never fetched on this
  // line: it is three-point too, which the paper does not say.
  EXPECT_EQ(got.n.three_point_by_scenario[5], got.n.scenario[5]);
  EXPECT_EQ(got.n.three_point_by_scenario[6], got.n.scenario[6]);
  EXPECT_EQ(got.n.three_point_by_scenario[3], got.n.scenario[3]);
  // Two corners missing at once is the rare case of an estimate carried into a move.
  EXPECT_LE(got.n.degraded_pixels, got.n.output_pixels / 100000);
}

INSTANTIATE_TEST_SUITE_P(K, OneRowCache, ::testing::Values(0.05, 0.2, 0.7),
                         [](const auto& info) { return "k" + std::to_string(int(info.param * 100)); });

// The steady-state loop is a shortcut through the same machine: with it and without it,
// every output byte, every pixel's kind and every counter agree - also when the frame
// buffer changes under the cache between lines (a bank swap mid-frame, where the cache
// still holds the old frame's pixels).
template <int C>
void expect_steady_loop_changes_nothing(double k, int w, int h) {
  const cv::Mat a = test_pattern(w, h, C, 0), b = 255 - test_pattern(w, h, C, 7);  // another frame, inverted
  CorrectionConfig cfg;
  cfg.width = w;
  cfg.height = h;
  cfg.k = k;
  static const MagnificationLut lut;
  const auto coords = DistortionPipeline(make_pipeline_params(cfg), lut.table().data()).frame();
  Frame<C> f[2];
  for (int loop = 0; loop < 2; ++loop) {
    Interpolator<C> it(InterpVariant::cache1, w, h, cfg.frac_bits);
    it.set_steady_loop(loop == 1);
    MatReader<C> ra{&a}, rb{&b};
    f[loop].out.create(h, w, a.type());
    f[loop].kinds.resize(coords.size());
    for (int frame = 0; frame < 2; ++frame) {
      it.begin_frame();
      it.prime(coords.data(), w, ra);
      for (int y = 0; y < h; ++y)
        it.scanline(coords.data() + std::size_t(y * w), w, f[loop].out.template ptr<std::uint8_t>(y),
                    (frame == 1 && y >= h / 3) ? rb : ra, f[loop].kinds.data() + std::size_t(y * w));
    }
    f[loop].n = it.counters();
  }
  EXPECT_EQ(cv::norm(f[0].out, f[1].out, cv::NORM_INF), 0.0) << "k=" << k;
  EXPECT_EQ(f[0].kinds, f[1].kinds) << "k=" << k;
  EXPECT_EQ(f[0].n.framestore_reads, f[1].n.framestore_reads);
  EXPECT_EQ(f[0].n.cache_reads, f[1].n.cache_reads);
  EXPECT_EQ(f[0].n.cache_writes, f[1].n.cache_writes);
  EXPECT_EQ(f[0].n.cache_alias_errors, f[1].n.cache_alias_errors);
  EXPECT_EQ(f[0].n.three_point_pixels, f[1].n.three_point_pixels);
  EXPECT_EQ(f[0].n.scenario, f[1].n.scenario);
}

TEST(OneRowCacheSteadyLoop, SameBitsKindsAndCountersAsTheGeneralLoop) {
  for (double k : {0.0, 0.05, 0.3, 0.6, 0.95}) {
    expect_steady_loop_changes_nothing<1>(k, 640, 480);
    expect_steady_loop_changes_nothing<3>(k, 320, 240);
  }
  expect_steady_loop_changes_nothing<1>(0.3, 1280, 720);
}

class TwoRowCache : public ::testing::TestWithParam<std::tuple<double, int>> {};

TEST_P(TwoRowCache, NoThreePointPixelAndBitIdenticalToTheReference) {
  const auto [k, w] = GetParam();
  const cv::Mat img = noise(w, w * 3 / 4, CV_8UC3);
  const auto ref = run<3>(img, k, InterpVariant::four);
  const auto got = run<3>(img, k, InterpVariant::cache2);
  EXPECT_EQ(cv::norm(got.out, ref.out, cv::NORM_INF), 0.0);
  EXPECT_EQ(got.n.three_point_pixels, 0u);
  EXPECT_EQ(got.n.degraded_pixels, 0u);
  EXPECT_EQ(got.n.cache_alias_errors, 0u) << "the 2-bit row tag";
  EXPECT_EQ(std::count(got.kinds.begin(), got.kinds.end(), std::uint8_t(PixelKind::exact)),
            std::ptrdiff_t(img.total()));
}

TEST_P(TwoRowCache, LookaheadFetchesFitOneReadPerClockWithoutStalls) {
  const auto [k, w] = GetParam();
  const int h = w * 3 / 4;
  const auto got = run<1>(noise(w, h, CV_8UC1), k, InterpVariant::cache2);
  EXPECT_EQ(got.n.lookahead_stalls, 0u);
  // At most one read a clock: the active pixels' clocks plus the lead in h-blanking.
  const LookaheadSchedule s;
  EXPECT_LE(got.n.framestore_reads, got.n.output_pixels);
  EXPECT_LE(got.n.blanking_reads, std::uint64_t(s.lead_clocks) * std::uint64_t(h));
  // Fewer reads than pixels: the two rows hold what the next line needs.
  EXPECT_LT(got.n.framestore_reads + got.n.blanking_reads, got.n.output_pixels + std::uint64_t(h));
}

INSTANTIATE_TEST_SUITE_P(KAndWidth, TwoRowCache,
                         ::testing::Combine(::testing::Values(0.0, 0.05, 0.3, 0.7, 0.95), ::testing::Values(640, 1280)),
                         [](const auto& info) {
                           return "k" + std::to_string(int(std::get<0>(info.param) * 100)) + "_w" +
                                  std::to_string(std::get<1>(info.param));
                         });

TEST(Interpolator, FourPointReadsFourTimesPerPixel) {
  const auto got = run<1>(noise(64, 48, CV_8UC1), 0.3, InterpVariant::four);
  EXPECT_EQ(got.n.framestore_reads, 4u * 64u * 48u);
  EXPECT_EQ(got.n.cache_reads, 0u);
}

TEST(Interpolator, OneReadPerPixelWithoutLookaheadCannotAvoidThreePoint) {
  // Why cache2 looks ahead: even a cache that keeps every pixel ever fetched in the frame
  // leaves pixels needing two never-fetched pixels in one read slot.
  CorrectionConfig cfg;
  cfg.k = 0.3;
  const MagnificationLut lut;
  const auto c = DistortionPipeline(make_pipeline_params(cfg), lut.table().data()).frame();
  std::vector<std::uint8_t> have(std::size_t(cfg.width + 1) * std::size_t(cfg.height + 1), 0);
  std::uint64_t two_new = 0;
  for (int y = 0; y < cfg.height; ++y)
    for (int x = 0; x < cfg.width; ++x) {
      const Coord q = c[std::size_t(y * cfg.width + x)];
      const int xi = q.x >> 8, yi = q.y >> 8;
      int fresh = 0;
      for (int corner = 0; corner < 4; ++corner) {
        auto& h = have[std::size_t(yi + (corner >> 1)) * std::size_t(cfg.width + 1) + std::size_t(xi + (corner & 1))];
        if (!h) ++fresh, h = 1;  // (at x = 0 the neighbourhood is loaded in blanking)
      }
      two_new += x > 0 && fresh >= 2;
    }
  EXPECT_GT(two_new, 1000u);
}

TEST(Interpolator, TwoRowCacheBeatsOneRowCache) {
  const cv::Mat img = noise(640, 480, CV_8UC1);
  for (double k : {0.2, 0.7}) {
    const auto one = run<1>(img, k, InterpVariant::cache1);
    const auto two = run<1>(img, k, InterpVariant::cache2);
    EXPECT_GT(one.n.cache_alias_errors, 0u) << "the one-bit y-offset aliases at k=" << k;
    EXPECT_GT(one.n.three_point_pixels, 1000u);
    EXPECT_EQ(two.n.three_point_pixels, 0u);
    const auto ref = run<1>(img, k, InterpVariant::four);
    EXPECT_GT(compare(two.out, ref.out).psnr_db, compare(one.out, ref.out).psnr_db);
  }
}

TEST(Interpolator, ZeroKIsTheIdentityForEveryVariant) {
  const cv::Mat img = noise(320, 240, CV_8UC3);
  for (auto v : {InterpVariant::four, InterpVariant::cache1, InterpVariant::cache2}) {
    const auto got = run<3>(img, 0.0, v);
    EXPECT_EQ(cv::norm(got.out, img, cv::NORM_INF), 0.0) << to_string(v);
  }
}

TEST(Interpolator, RgbChannelsAreIndependent) {
  // Each channel of an RGB run equals the grey run of that channel alone.
  const cv::Mat rgb = noise(320, 240, CV_8UC3);
  std::vector<cv::Mat> planes;
  cv::split(rgb, planes);
  for (auto v : {InterpVariant::four, InterpVariant::cache1, InterpVariant::cache2}) {
    const auto colour = run<3>(rgb, 0.4, v);
    std::vector<cv::Mat> out;
    cv::split(colour.out, out);
    for (int ch = 0; ch < 3; ++ch) {
      const auto grey = run<1>(planes[std::size_t(ch)], 0.4, v);
      EXPECT_EQ(cv::norm(out[std::size_t(ch)], grey.out, cv::NORM_INF), 0.0) << to_string(v) << " channel " << ch;
    }
  }
}

TEST(Bilinear, ThreePointFormulaEqualsPlanarPatchSubstitution) {
  // 2004 eq. 5: (1-xf)A + (xf-yf)B + yf D, evaluated in real numbers.
  for (int a : {0, 17, 255})
    for (int b : {3, 128, 250})
      for (int d : {0, 99, 255})
        for (int xf = 0; xf < 256; xf += 37)
          for (int yf = 0; yf < 256; yf += 41) {
            const int v[4] = {a, b, 0, d};
            const int c = planar_estimate(kC, v);
            const double exact = ((256 - xf) * a + (xf - yf) * b + yf * d) / 256.0;
            const int want = std::clamp(int(std::floor(exact + 0.5)), 0, 255);
            ASSERT_EQ(bilinear(a, b, c, d, xf, yf, 8), want) << a << " " << b << " " << d << " " << xf << " " << yf;
          }
}

TEST(Bilinear, WeightsSumToOne) {
  for (int xf = 0; xf < 256; ++xf)
    for (int yf = 0; yf < 256; yf += 5) ASSERT_EQ(bilinear(200, 200, 200, 200, xf, yf, 8), 200);
}

// Pacing (LineTiming): the clock each pixel enters the interpolator, at N clocks a pixel slot.
namespace {
struct FlatReader {
  std::vector<std::uint8_t> img = std::vector<std::uint8_t>(64 * 64, 7);
  const std::uint8_t* operator()(int x, int y) const { return img.data() + y * 64 + x; }
};
// A line whose neighbourhood jumps three rows every other pixel: four fetches a pixel there,
// more than the fetch unit's one a clock.
std::vector<Coord> jumpy_line(int n) {
  std::vector<Coord> c(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) c[std::size_t(i)] = {i * 256 / 2, (i % 2 ? 40 : 4) * 256};
  return c;
}
}  // namespace

TEST(LineTiming, OneRowCacheAndFourReadsAreAffineInTheirSlots) {
  FlatReader r;
  std::vector<std::uint8_t> out(64);
  const std::vector<Coord> line = jumpy_line(64);
  Interpolator<1> one(InterpVariant::cache1, 64, 64, 8), four(InterpVariant::four, 64, 64, 8);
  one.scanline(line.data(), 64, out.data(), r);
  four.scanline(line.data(), 64, out.data(), r);
  EXPECT_EQ(one.last_line().go(10), 4u + 10) << "4 line-start loads, then one pixel a clock";
  EXPECT_EQ(one.timing_at(3, 64).go(10), 4u + 3 * 10) << "a pixel in each 3-clock slot";
  EXPECT_EQ(four.last_line().go(10), 3u + 4 * 10) << "pixel 0's reads, then 4 clocks a pixel";
  EXPECT_EQ(four.timing_at(2, 64).go(10), 3u + 4 * 10) << "4 reads do not fit 2 clocks";
  EXPECT_EQ(four.timing_at(6, 64).go(10), 3u + 6 * 10);
  EXPECT_EQ(four.last_line().cycles, 4u * 64);
}

TEST(LineTiming, TwoRowCacheStallsWhereFetchesOutrunAClockAPixelAndNotWithMoreClocks) {
  FlatReader r;
  std::vector<std::uint8_t> out(64);
  const std::vector<Coord> line = jumpy_line(64);
  Interpolator<1> two(InterpVariant::cache2, 64, 64, 8);
  two.scanline(line.data(), 64, out.data(), r);
  const LineTiming at1 = two.last_line();
  ASSERT_NE(at1.go_clocks, nullptr);
  EXPECT_GT(at1.stalls, 0u);
  EXPECT_EQ(two.counters().lookahead_stalls, at1.stalls);
  for (int p = 1; p < 64; ++p) EXPECT_GT(at1.go(p), at1.go(p - 1)) << p;
  // Four clocks a pixel leave room for every fetch: each pixel in its own slot.
  const LineTiming at4 = two.timing_at(4, 64);
  EXPECT_EQ(at4.stalls, 0u);
  for (int p = 0; p < 64; ++p) EXPECT_EQ(at4.go(p), at4.lead + 4u * std::uint64_t(p)) << p;
  // Asking changes nothing of the line as run.
  EXPECT_EQ(two.last_line().stalls, at1.stalls);
  EXPECT_EQ(two.counters().lookahead_stalls, at1.stalls);
  // Paced at 4 for real, the next line has no stall either.
  two.set_pacing(4);
  two.scanline(line.data(), 64, out.data(), r);
  EXPECT_EQ(two.last_line().stalls, 0u);
  EXPECT_EQ(two.pacing(), 4);
}

// The frame plan (cache1) against the machine: the same output bytes, pixel kinds and every
// counter, frame after frame, through a frame that builds the plan, frames made from it, bank
// swaps mid-frame (torn frames: the cache still holds the old frame's pixels), two swaps in a
// frame, a swap between the priming pass and line 0, data changed in place after
// source_will_change, coordinates that change in the middle of a frame made from the plan,
// and a new mapping that builds a new plan.
namespace {

void expect_same_counters(const InterpCounters& a, const InterpCounters& b, const std::string& where) {
  EXPECT_EQ(a.output_pixels, b.output_pixels) << where;
  EXPECT_EQ(a.framestore_reads, b.framestore_reads) << where;
  EXPECT_EQ(a.blanking_reads, b.blanking_reads) << where;
  EXPECT_EQ(a.priming_reads, b.priming_reads) << where;
  EXPECT_EQ(a.cache_reads, b.cache_reads) << where;
  EXPECT_EQ(a.cache_writes, b.cache_writes) << where;
  EXPECT_EQ(a.scenario, b.scenario) << where;
  EXPECT_EQ(a.three_point_by_scenario, b.three_point_by_scenario) << where;
  EXPECT_EQ(a.three_point_pixels, b.three_point_pixels) << where;
  EXPECT_EQ(a.degraded_pixels, b.degraded_pixels) << where;
  EXPECT_EQ(a.cache_alias_errors, b.cache_alias_errors) << where;
  EXPECT_EQ(a.lookahead_stalls, b.lookahead_stalls) << where;
}

std::vector<Coord> mapping(CorrectionConfig cfg) {
  static const MagnificationLut lut;
  return DistortionPipeline(make_pipeline_params(cfg), lut.table().data()).frame();
}

// frame_given: the caller gives the plan its frame of coordinates by place and id
// (set_coordinate_frame) instead of having the rows compared.
template <int C>
void expect_plan_changes_nothing(CorrectionConfig cfg, bool frame_given = false, InterpVariant v = InterpVariant::cache1) {
  const int w = cfg.width, h = cfg.height;
  const auto map1 = mapping(cfg);
  CorrectionConfig other = cfg;
  other.k = cfg.k * 0.5 + 0.1;
  const auto map2 = mapping(other);
  const cv::Mat a = test_pattern(w, h, C, 0), b = 255 - test_pattern(w, h, C, 7);
  cv::Mat m = noise(w, h, C == 1 ? CV_8UC1 : CV_8UC3);  // changed in place in frame 5
  MatReader<C> ra{&a}, rb{&b}, rm{&m};
  Interpolator<C> plan(v, w, h, cfg.frac_bits), ref(v, w, h, cfg.frac_bits);
  ref.set_plan(false);
  std::vector<std::uint8_t> out[2], kinds[2];
  for (int i = 0; i < 2; ++i) out[i].resize(std::size_t(w) * C), kinds[i].resize(std::size_t(w));
  const int frames = 12;
  for (int frame = 0; frame < frames; ++frame) {
    // Which data and which coordinates each line reads (-1: the priming pass).
    auto reader = [&](int y) -> MatReader<C>& {
      switch (frame) {
        case 3: return y < h / 3 ? ra : rb;                       // one swap
        case 4: return y < 0 ? rb : y < 2 * h / 3 ? ra : rb;      // swaps before line 0 and at 2h/3
        case 5: return rm;                                        // changed in place at h/2
        case 6: return y < h / 4 ? rm : rb;  // a swap, the old bank rewritten at h/3, new coordinates at h/2
        case 10: return y < 1 ? ra : rb;                          // a swap at line 1 (new plan)
        default: return ra;
      }
    };
    auto coords = [&](int y) {
      const bool second = frame >= 7 || (frame == 6 && y >= h / 2);
      return (second ? map2 : map1).data() + std::size_t(std::max(y, 0)) * std::size_t(w);
    };
    if (frame == 5 || frame == 6) m = noise(w, h, C == 1 ? CV_8UC1 : CV_8UC3);
    if (frame_given) plan.set_coordinate_frame(frame >= 7 ? map2.data() : map1.data(), frame >= 7 ? 2 : 1);
    for (auto* it : {&plan, &ref}) {
      it->begin_frame();
      it->prime(coords(-1), w, reader(-1));
    }
    for (int y = 0; y < h; ++y) {
      if ((frame == 5 && y == h / 2) || (frame == 6 && y == h / 3)) {
        plan.source_will_change(m.data);
        cv::bitwise_not(m, m);
      }
      plan.scanline(coords(y), w, out[0].data(), reader(y), kinds[0].data());
      ref.scanline(coords(y), w, out[1].data(), reader(y), kinds[1].data());
      const std::string where = "frame " + std::to_string(frame) + " line " + std::to_string(y) + " k=" +
                                std::to_string(cfg.k) + " C=" + std::to_string(C);
      ASSERT_EQ(out[0], out[1]) << where;
      ASSERT_EQ(kinds[0], kinds[1]) << where;
      // The line's schedule (cache2's look-ahead: stalls, when each pixel went), also replayed
      // at another pacing.
      for (int pace = 0; pace < (y % 97 == 0 ? 3 : 1); ++pace) {
        const LineTiming lp = pace ? plan.timing_at(pace, w) : plan.last_line();
        const LineTiming lr = pace ? ref.timing_at(pace, w) : ref.last_line();
        ASSERT_EQ(lp.lead, lr.lead) << where;
        ASSERT_EQ(lp.cycles, lr.cycles) << where;
        ASSERT_EQ(lp.stalls, lr.stalls) << where;
        ASSERT_EQ(lp.step, lr.step) << where;
        ASSERT_EQ(lp.go_clocks == nullptr, lr.go_clocks == nullptr) << where;
        for (int x = 0; lp.go_clocks && x < w; ++x) ASSERT_EQ(lp.go_clocks[x], lr.go_clocks[x]) << where << " x " << x;
      }
      if (y % 61 == 0 || y == h - 1) expect_same_counters(plan.counters(), ref.counters(), where);
    }
  }
  expect_same_counters(plan.counters(), ref.counters(), "end");
  if (v == InterpVariant::cache2) {
    EXPECT_GE(plan.plan_stats().lines_replayed, std::uint64_t(4 * h)) << "frames 1, 2, 8, 9 and 11 whole; k=" << cfg.k;
  }
  if (v == InterpVariant::cache1) {
    const PlanStats s = plan.plan_stats();
    EXPECT_EQ(s.frames_built, 2u) << "frames 0 and 7 (each mapping's first), k=" << cfg.k << " C=" << C;
    EXPECT_EQ(s.frames_replayed, 10u) << "frames 1..6 (6 leaves the plan mid-way) and 8..11";
    EXPECT_GT(s.lines_replayed, std::uint64_t(5 * h));
    EXPECT_GE(s.epochs, 5u);
    EXPECT_GE(s.materialised, 5u);
    EXPECT_GE(s.captures, 2u);
  }
}

}  // namespace

TEST(FramePlan, SameBitsKindsAndCountersAsTheMachine) {
  for (double k : {0.0, 0.05, 0.3, 0.6, 0.95}) {
    CorrectionConfig cfg;
    cfg.k = k;
    expect_plan_changes_nothing<1>(cfg);
    cfg.width = 320;
    cfg.height = 240;
    expect_plan_changes_nothing<3>(cfg);
  }
}

TEST(FramePlan, TwoRowCacheSameBitsCountersAndScheduleAsTheMachine) {
  for (double k : {0.0, 0.3, 0.95}) {
    CorrectionConfig cfg;
    cfg.k = k;
    expect_plan_changes_nothing<1>(cfg, false, InterpVariant::cache2);
    cfg.width = 320;
    cfg.height = 240;
    expect_plan_changes_nothing<3>(cfg, false, InterpVariant::cache2);
    expect_plan_changes_nothing<1>(cfg, true, InterpVariant::cache2);
  }
  CorrectionConfig cfg;
  cfg.k = 0.4;
  cfg.centre_x = 250;
  cfg.centre_y = 300;
  cfg.norm = Normalisation::edge;
  expect_plan_changes_nothing<3>(cfg, false, InterpVariant::cache2);
}

TEST(FramePlan, SameBitsWithTheCoordinateFrameGivenByPlace) {
  for (double k : {0.05, 0.6}) {
    CorrectionConfig cfg;
    cfg.k = k;
    expect_plan_changes_nothing<1>(cfg, true);
    cfg.width = 320;
    cfg.height = 240;
    expect_plan_changes_nothing<3>(cfg, true);
  }
}

TEST(FramePlan, SameBitsOffCentreEdgeNormalisationAndOtherFractionBits) {
  CorrectionConfig cfg;
  cfg.k = 0.4;
  cfg.centre_x = 250;
  cfg.centre_y = 300;
  cfg.norm = Normalisation::edge;
  expect_plan_changes_nothing<3>(cfg);
  cfg.frac_bits = 5;
  expect_plan_changes_nothing<1>(cfg);
  cfg = CorrectionConfig{};
  cfg.width = 1280;
  cfg.height = 720;
  cfg.k = 0.3;
  expect_plan_changes_nothing<1>(cfg);
}

namespace {

// Each Highway target four_point_row was compiled for and this CPU runs, forced in turn, the
// dispatch checked to run it; then the dispatch is given back every target.
struct EveryFourPointTarget {
  ~EveryFourPointTarget() { hwy::SetSupportedTargetsForTest(0); }
  template <class F>
  void each(F&& check) {
    const std::vector<std::int64_t> targets = four_point_row_targets();
    ASSERT_FALSE(targets.empty());
    for (std::int64_t t : targets) {
      hwy::SetSupportedTargetsForTest(t);
      const std::string name = hwy::TargetName(t);
      ASSERT_EQ(four_point_row_target(), name);
      SCOPED_TRACE("target " + name);
      // Vector code on every target but Highway's one-lane baseline (or its emulation).
      EXPECT_EQ(four_point_row_vectorised(), name != "SCALAR" && name != "EMU128");
      check();
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
};

// four_point_row against the scalar code on q[0..n): the same bytes, nothing written past
// out[n·C), and with `expect` = q the comparison says equal.
void expect_row_equals_scalar(const std::uint8_t* frame, int w, int h, int c, int f, const std::vector<Coord>& q,
                              int n) {
  std::vector<std::uint8_t> ref(std::size_t(n) * std::size_t(c));
  four_point_row_scalar(frame, w, h, c, f, q.data(), n, ref.data());
  std::vector<std::uint8_t> vec(ref.size() + 64, 0xA5);
  ASSERT_TRUE(four_point_row(frame, w, h, c, f, q.data(), n, vec.data()));
  ASSERT_TRUE(std::equal(ref.begin(), ref.end(), vec.begin())) << "n " << n;
  ASSERT_TRUE(std::all_of(vec.begin() + std::ptrdiff_t(ref.size()), vec.end(), [](std::uint8_t b) { return b == 0xA5; }))
      << "written past the row, n " << n;
  std::fill(vec.begin(), vec.end(), 0xA5);
  const std::vector<Coord> expect(q.begin(), q.begin() + n);
  ASSERT_TRUE(four_point_row(frame, w, h, c, f, q.data(), n, vec.data(), expect.data())) << "n " << n;
  ASSERT_TRUE(std::equal(ref.begin(), ref.end(), vec.begin())) << "n " << n;
}

// A frame of exactly W × H × C bytes between two inaccessible pages (one right after its last
// byte; one right before its first, for a second copy): a read outside it faults, in any build.
class GuardedFrame {
 public:
  GuardedFrame(const std::vector<std::uint8_t>& px, bool guard_end) {
    const std::size_t page = std::size_t(sysconf(_SC_PAGESIZE));
    const std::size_t pages = (px.size() + page - 1) / page;
    size_ = (pages + 2) * page;
    void* m = mmap(nullptr, size_, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    EXPECT_NE(m, MAP_FAILED);
    base_ = static_cast<std::uint8_t*>(m);
    EXPECT_EQ(mprotect(base_ + page, pages * page, PROT_READ | PROT_WRITE), 0);
    frame_ = guard_end ? base_ + page + pages * page - px.size() : base_ + page;
    std::copy(px.begin(), px.end(), frame_);
  }
  ~GuardedFrame() { munmap(base_, size_); }
  GuardedFrame(const GuardedFrame&) = delete;
  GuardedFrame& operator=(const GuardedFrame&) = delete;
  const std::uint8_t* data() const { return frame_; }

 private:
  std::uint8_t* base_ = nullptr;
  std::uint8_t* frame_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace

TEST(FramePlan, VectorRowEqualsTheScalarFourPointOnEveryTarget) {
  // Every pixel of a strongly distorted frame, and coordinates past every edge of the image;
  // whole rows and rows ending in every tail length (4, 8, 16 lanes).
  EveryFourPointTarget().each([] {
    for (int c : {1, 3}) {
      for (int f : {8, 3, 10}) {
        SCOPED_TRACE("channels " + std::to_string(c) + " F " + std::to_string(f));
        CorrectionConfig cfg;
        cfg.width = 200;
        cfg.height = 150;
        cfg.k = 0.9;
        cfg.frac_bits = f;
        std::vector<Coord> q = mapping(cfg);
        cv::RNG rng(7);
        for (int i = 0; i < 3000; ++i)
          q.push_back({rng.uniform(-(3 << f), (cfg.width + 3) << f), rng.uniform(-(3 << f), (cfg.height + 3) << f)});
        for (int i = 0; i < 64; ++i)
          q.push_back({(cfg.width - 1 - i % 3) << f | (i & ((1 << f) - 1)), (cfg.height - 1 - i / 3 % 3) << f});
        const cv::Mat img = noise(cfg.width, cfg.height, c == 1 ? CV_8UC1 : CV_8UC3);
        const int n = int(q.size());
        for (int m : {n, n - 1, n - 7, n - 15, 0, 1, 3, 5, 9, 17, 31})
          expect_row_equals_scalar(img.data, cfg.width, cfg.height, c, f, q, m);
        // A row of the mapping alone (every neighbourhood inside: the vector code throughout).
        const std::vector<Coord> row(q.begin() + 75 * cfg.width, q.begin() + 76 * cfg.width);
        expect_row_equals_scalar(img.data, cfg.width, cfg.height, c, f, row, cfg.width);
      }
    }
  });
}

TEST(FramePlan, VectorRowComparesEveryCoordinateWithTheExpectedRow) {
  // One coordinate differing from the expected row, at every position (first lane, group
  // boundaries, a group that falls back to the scalar code, the tail): not equal, and the
  // pixels are still those of q.
  EveryFourPointTarget().each([] {
    const int w = 64, h = 40, f = 8, n = 77;
    std::vector<Coord> q;
    cv::RNG rng(3);
    for (int i = 0; i < n; ++i) {
      const bool edge = i >= 32 && i < 36;  // past the left edge: that group is the scalar code's
      q.push_back({edge ? -rng.uniform(1, 3 << f) : rng.uniform(0, (w - 1) << f), rng.uniform(0, (h - 1) << f)});
    }
    for (int c : {1, 3}) {
      SCOPED_TRACE("channels " + std::to_string(c));
      const cv::Mat img = noise(w, h, c == 1 ? CV_8UC1 : CV_8UC3);
      std::vector<std::uint8_t> ref(std::size_t(n * c)), vec(ref.size());
      four_point_row_scalar(img.data, w, h, c, f, q.data(), n, ref.data());
      for (int len : {n, n - 1, 16, 15, 4, 1}) {
        for (int p = 0; p < len; ++p) {
          for (bool in_y : {false, true}) {
            std::vector<Coord> expect = q;
            (in_y ? expect[std::size_t(p)].y : expect[std::size_t(p)].x) ^= 1 << (p % 20);
            std::fill(vec.begin(), vec.end(), 0);
            ASSERT_FALSE(four_point_row(img.data, w, h, c, f, q.data(), len, vec.data(), expect.data()))
                << "n " << len << " differing at " << p << (in_y ? " y" : " x");
            ASSERT_TRUE(std::equal(ref.begin(), ref.begin() + len * c, vec.begin())) << "n " << len << " at " << p;
          }
        }
        // A difference past n is none of the row's.
        std::vector<Coord> expect = q;
        if (len < n) expect[std::size_t(len)].x ^= 1;
        EXPECT_TRUE(four_point_row(img.data, w, h, c, f, q.data(), len, vec.data(), expect.data())) << "n " << len;
      }
    }
  });
}

TEST(FramePlan, VectorRowReadsNothingOutsideTheFrame) {
  // Neighbourhoods touching the frame's first and last pixels, on frames down to 2 × 2, the
  // frame of exactly W × H × C bytes with an inaccessible page either side.
  EveryFourPointTarget().each([] {
    for (const auto& [w, h] : {std::pair{2, 2}, {3, 2}, {2, 5}, {5, 3}, {37, 11}, {200, 150}}) {
      for (int c : {1, 3}) {
        SCOPED_TRACE("frame " + std::to_string(w) + "x" + std::to_string(h) + " channels " + std::to_string(c));
        const int f = 6;
        cv::RNG rng(unsigned(w * 100 + h * 10 + c));
        std::vector<std::uint8_t> px(std::size_t(w) * std::size_t(h) * std::size_t(c));
        for (auto& b : px) b = std::uint8_t(rng.uniform(0, 256));
        // Groups of one corner each (all inside: the vector code), then mixed, then a tail.
        std::vector<Coord> q;
        auto at = [&](int x0, int y0) { q.push_back({x0 << f | rng.uniform(0, 1 << f), y0 << f | rng.uniform(0, 1 << f)}); };
        for (int i = 0; i < 64; ++i) at(std::max(0, w - 2 - i % 3), h - 2);        // last rows, last columns
        for (int i = 0; i < 64; ++i) at(std::min(w - 2, i % 3), 0);                // first rows, first columns
        for (int i = 0; i < 64; ++i) at(std::min(w - 2, i % 2 ? w - 2 : i % 4), i % 3 ? h - 2 : 0);
        for (int i = 0; i < 64; ++i) at(w - 1, h - 1);                              // past the last pixel: clamped
        for (int i = 0; i < 13; ++i) at(w - 2, h - 2);
        for (bool guard_end : {true, false}) {
          const GuardedFrame frame(px, guard_end);
          for (int n : {int(q.size()), 64, 63, 5})
            expect_row_equals_scalar(frame.data(), w, h, c, f, q, n);
        }
      }
    }
  });
}

// A short run (a sweep's point of a few frames) gains from a plan built on its first frame; a
// stream whose coordinates change every frame must not pay for a plan every frame.
TEST(FramePlan, BuiltOnAMappingsFirstFrameButNotOnEveryFrameOfAChangingMapping) {
  CorrectionConfig cfg;
  cfg.width = 320;
  cfg.height = 240;
  const int w = cfg.width, h = cfg.height;
  const cv::Mat img = noise(w, h, CV_8UC1);
  MatReader<1> read{&img};
  Interpolator<1> plan(InterpVariant::cache1, w, h, cfg.frac_bits), ref(InterpVariant::cache1, w, h, cfg.frac_bits);
  ref.set_plan(false);
  std::vector<std::uint8_t> out[2];
  for (auto& o : out) o.resize(std::size_t(w));
  // Frames 0-1 one mapping, 2-6 a new one each, 7-9 one again.
  const double ks[] = {0.2, 0.2, 0.3, 0.35, 0.4, 0.45, 0.5, 0.6, 0.6, 0.6};
  for (int frame = 0; frame < 10; ++frame) {
    cfg.k = ks[frame];
    const auto map = mapping(cfg);
    for (auto* it : {&plan, &ref}) {
      it->begin_frame();
      it->prime(map.data(), w, read);
    }
    for (int y = 0; y < h; ++y) {
      const Coord* row = map.data() + std::size_t(y) * std::size_t(w);
      plan.scanline(row, w, out[0].data(), read, nullptr);
      ref.scanline(row, w, out[1].data(), read, nullptr);
      ASSERT_EQ(out[0], out[1]) << "frame " << frame << " line " << y;
    }
    expect_same_counters(plan.counters(), ref.counters(), "frame " + std::to_string(frame));
  }
  const PlanStats s = plan.plan_stats();
  EXPECT_EQ(s.frames_built, 3u) << "frame 0 (the first mapping's first), 2 (the last plan was replayed), 8 (a repeat)";
  EXPECT_EQ(s.frames_replayed, 2u) << "frames 1 and 9";
}
