// Whole-board runs of the hd720 platform.  Each test elaborates its own board, so each runs
// in its own process (ctest does that; directly: --gtest_filter=Hd720.<Test>).
#include <gtest/gtest.h>

#include <map>

#include "common/checksum.h"
#include "common/luma.h"
#include "hd720/hd720.h"
#include "resampling_unit/row_schedule.h"
#include <cstdio>

using namespace lensvp;

namespace {

platform::Hd720Config config(int frames, int fps, double clock = 105.0, int fifo = platform::Hd720Config::kDefaultOutputFifo) {
  platform::Hd720Config c;
  c.frames = frames;
  c.fps = fps;
  c.clock_mhz = clock;
  c.output_fifo = fifo;
  return c;
}

// The unit's work over a frame, for replaying it through an output FIFO (row_schedule.h).
models::RowWork row_work(const platform::Hd720& b) {
  return models::ResamplingUnit::row_work(*b.core, b.unit.datapath(), b.line_buffer.geometry().capacity());
}

std::uint64_t late_at(const platform::Hd720& b, const models::Hd720Timing& t, double mhz, int depth) {
  return models::late_pixels_through_fifo(row_work(b), mhz, depth, models::display_raster(t),
                                          t.frame_period().to_seconds() * 1e12);
}

// The smallest output FIFO with which the paper's unit holds 720p50 at 105 MHz (found by
// bisection over the replay in Hd720.SmallestFifoFor720p50At105MHz).
constexpr int kMinFifo720p50 = 378;

std::unique_ptr<platform::Hd720> run(const platform::Hd720Config& c) {
  sc_core::sc_report_handler::set_actions(sc_core::SC_WARNING, sc_core::SC_DO_NOTHING);
  sc_core::sc_report_handler::set_actions(sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
  auto b = std::make_unique<platform::Hd720>("hd720", c);
  tlm::tlm_global_quantum::instance().set(b->video.line_period());
  sc_core::sc_start();
  return b;
}

// The frame rate the unit's busiest frame allows: its clock over its cycles.
double unit_fps(const platform::Hd720& b) { return b.cfg.clock_mhz * 1e6 / double(b.unit.max_frame_cycles()); }

}  // namespace

TEST(Hd720, Sustains720p50WithoutUnderruns) {
  const auto b = run(config(8, 50));
  ASSERT_EQ(b->sink.frames().size(), 8u);
  EXPECT_EQ(b->sink.underruns(), 0u);
  for (const auto& f : b->sink.frames()) EXPECT_FALSE(f.torn) << "frame " << f.frame;
  EXPECT_NEAR(sc_core::sc_time_stamp().to_seconds(), 8 / 50.0, 1e-3);
  EXPECT_LE(b->unit.required_clock_mhz(), 105.0);
  EXPECT_GE(unit_fps(*b), 50.0);
  EXPECT_EQ(b->frame_store.bank_stats(0).conflicts + b->frame_store.bank_stats(1).conflicts, 0u);
}

TEST(Hd720, CannotSustain720p60AndSaysByHowMuch) {
  const auto b = run(config(4, 60));
  EXPECT_GT(b->sink.underruns(), 0u);
  for (const auto& f : b->sink.frames()) EXPECT_GT(f.underruns, 0u) << "frame " << f.frame;
  // The unit restarts at every vsync: each frame falls behind by the same amount, the lag of
  // one frame never reaches the next, and the run ends with its last frame.
  const auto& frames = b->sink.frames();
  ASSERT_EQ(frames.size(), 4u);
  for (std::size_t i = 1; i < frames.size(); ++i) EXPECT_EQ(frames[i].underruns, frames[0].underruns) << "frame " << i;
  EXPECT_NEAR(sc_core::sc_time_stamp().to_seconds(), 4 / 60.0, 1e-3);
  // 52.5 Mpix/s over 1280 x 720 pixels a frame: 56.97 frames/s, below 60.
  const double predicted = b->unit.datapath().pixel_rate() / (1280.0 * 720.0);
  EXPECT_NEAR(predicted, 56.97, 0.01);
  EXPECT_LT(unit_fps(*b), 60.0);
  EXPECT_NEAR(unit_fps(*b), predicted, 0.01 * predicted);
  // On average the unit needs 2 x 1280 clocks a line period of 1650 samples: 115.2 MHz.
  const double average = 2.0 * 1280 * 74.25 / 1650;
  EXPECT_NEAR(average, 115.2, 0.01);
  EXPECT_GT(b->unit.required_clock_mhz(), 105.0);
  EXPECT_NEAR(b->unit.required_clock_mhz(), average, 0.01 * average);
}

// No depth of output FIFO makes 720p60 at 105 MHz: the unit's average rate is too low (a FIFO
// of a whole frame and more included).
TEST(Hd720, Sixty720pFramesFailAtAnyFifoDepth) {
  const platform::Hd720 b("hd720", config(1, 60));
  const models::Hd720Timing t60 = models::hd720_timing(60);
  for (int depth : {1, 64, 512, 4096, 65536, 1280 * 720, models::kMaxOutputFifo})
    EXPECT_GT(late_at(b, t60, 105.0, depth), 0u) << "depth " << depth;
}

TEST(Hd720, Sixty720pFramesFailWithAWholeFrameOfFifo) {
  const auto b = run(config(2, 60, 105.0, 1280 * 720));
  for (const auto& f : b->sink.frames()) EXPECT_GT(f.underruns, 0u) << "frame " << f.frame;
}

// The buffering the paper's 52.5 Mpix/s -> 720p50 argument needs: the unit makes a row over the
// whole line period, the sink shows it in the 1280 active samples.
TEST(Hd720, SmallestFifoFor720p50At105MHz) {
  const platform::Hd720 b("hd720", config(1, 50));
  const models::Hd720Timing t50 = models::hd720_timing(50);
  int lo = 1, hi = 4096;  // late at lo, on time at hi
  ASSERT_GT(late_at(b, t50, 105.0, lo), 0u);
  ASSERT_EQ(late_at(b, t50, 105.0, hi), 0u);
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    (late_at(b, t50, 105.0, mid) ? lo : hi) = mid;
  }
  std::printf("smallest output FIFO for 720p50 at 105 MHz: %d pixels\n", hi);
  EXPECT_EQ(hi, kMinFifo720p50);
  EXPECT_LE(hi, platform::Hd720Config::kDefaultOutputFifo) << "the default holds 720p50";
  EXPECT_EQ(late_at(b, t50, 105.0, platform::Hd720Config::kDefaultOutputFifo), 0u);
}

// The whole board agrees with the replay on both sides of that depth.
TEST(Hd720, HoldsAt720p50WithTheSmallestFifo) {
  EXPECT_EQ(run(config(2, 50, 105.0, kMinFifo720p50))->sink.underruns(), 0u);
}
TEST(Hd720, UnderrunsAt720p50WithOnePixelLessFifo) {
  EXPECT_GT(run(config(2, 50, 105.0, kMinFifo720p50 - 1))->sink.underruns(), 0u);
}

// The required clock is the edge: no underrun just above it, underruns just below (the
// clock found from the replay, before the board is built).
double required_by_replay(const platform::Hd720Config& c) {
  resampler::ResamplerConfig rc;
  rc.line_buffer_lines = c.line_buffer_lines;
  const resampler::FineResampler core(platform::hd720_mesh(c), resampler::make_fir_bank(c.taps, c.phases, c.window), rc);
  models::LineBufferGeometry g;
  g.lines = c.line_buffer_lines;
  const models::RowWork w = models::ResamplingUnit::row_work(core, models::UnitDatapath{}, g.capacity());
  return models::ResamplingUnit::fifo_required_clock_mhz(w, c.output_fifo, models::hd720_timing(c.fps));
}

TEST(Hd720, NoUnderrunJustAboveTheRequiredClock) {
  platform::Hd720Config c = config(2, 50);
  const double need = required_by_replay(c);
  c.clock_mhz = need * (1 + 2 * models::kRequiredClockTolerance);
  const auto b = run(c);
  EXPECT_EQ(b->sink.underruns(), 0u);
  EXPECT_NEAR(b->unit.required_clock_mhz(), need, need * models::kRequiredClockTolerance);
  EXPECT_LT(need, 105.0);
}

TEST(Hd720, UnderrunsJustBelowTheRequiredClock) {
  platform::Hd720Config c = config(2, 50);
  c.clock_mhz = required_by_replay(c) * (1 - 2 * models::kRequiredClockTolerance);
  EXPECT_GT(run(c)->sink.underruns(), 0u);
}

TEST(Hd720, SixtyFramesASecondAtAFasterClock) {
  const auto b = run(config(4, 60, 120.0));
  EXPECT_EQ(b->sink.underruns(), 0u);
  EXPECT_NEAR(b->unit.datapath().pixel_rate(), 60e6, 1.0);
  EXPECT_LE(b->unit.required_clock_mhz(), 120.0);
  EXPECT_GE(unit_fps(*b), 60.0);
}

// A bank other than the paper's reaches both units and the line buffer (one memory a tap), and
// the output is still the core's, bit for bit, with that bank.
TEST(Hd720, AnotherFirBankIsCarriedThroughBitExactly) {
  platform::Hd720Config c = config(4, 50);
  c.taps = 9;
  c.phases = 32;
  c.window = resampler::Window::hann;
  const auto b = run(c);
  EXPECT_EQ(b->line_buffer.geometry().taps, 9);
  EXPECT_EQ(b->sink.underruns(), 0u);
  resampler::ResamplerConfig rc;
  rc.line_buffer_lines = c.line_buffer_lines;
  const resampler::FineResampler ref(platform::hd720_mesh(c), resampler::make_fir_bank(9, 32, resampler::Window::hann),
                                     rc);
  const resampler::FineResampler paper(platform::hd720_mesh(c), resampler::make_fir_bank(), rc);
  models::FrameSource source("@pattern", {1280, 720}, 16.0 / 9.0);
  const cv::Mat in = source.frame(b->sink.frames().back().source_frame);
  EXPECT_EQ(cv::norm(b->sink.last_image(), ref.process(in), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(b->sink.last_image(), paper.process(in), cv::NORM_INF), 0.0);
}

TEST(Hd720, DisplayedFramesAreBitIdenticalToTheCore) {
  const auto b = run(config(7, 50));
  models::FrameSource source("@pattern", {1280, 720}, 16.0 / 9.0);
  std::map<int, std::uint64_t> expected;
  int compared = 0;
  for (const auto& f : b->sink.frames()) {
    if (f.source_frame < 0) continue;
    ASSERT_FALSE(f.torn);
    ASSERT_EQ(f.underruns, 0u);
    if (!expected.count(f.source_frame)) {
      const cv::Mat want = b->core->process(source.frame(f.source_frame));
      expected[f.source_frame] = models::fnv1a64(want.data, want.total() * want.elemSize());
    }
    EXPECT_EQ(f.checksum, expected[f.source_frame]) << "output frame " << f.frame << " from input " << f.source_frame;
    ++compared;
  }
  EXPECT_GE(compared, 5);
  // The last frame pixel by pixel (a checksum match could hide nothing, but a mismatch shows where).
  const cv::Mat want = b->core->process(source.frame(b->sink.frames().back().source_frame));
  EXPECT_EQ(cv::norm(b->sink.last_image(), want, cv::NORM_INF), 0.0);
}

TEST(Hd720, LatencyIsHalfTheLineBufferPlusThePipeline) {
  const platform::Hd720 b("hd720", config(1, 50));
  const int lead = b.unit.lead_lines(), needed = b.core->lines_needed();
  // The unit waits for the input rows below its output row: the reach plus half the taps.
  EXPECT_EQ(lead, b.core->max_row_reach() + 3);
  EXPECT_NEAR(lead, needed / 2.0, 1.0);
  EXPECT_LE(needed, 31) << "the default lens fits the paper's 31-line buffer";
  // 2 displacement + 1 block-RAM read + 2 x 5 FIR (multiply, 3 adder levels, round) + 1 shift register.
  EXPECT_EQ(b.unit.datapath().latency_clocks(), 14);
  // In clocks: lead input lines of 1980 samples at 74.25 MHz (2800 clocks of 105 MHz) + the pipeline.
  EXPECT_EQ(b.unit.latency_clocks(b.video.line_period()), std::uint64_t(lead) * 2800 + 14);
}

TEST(Hd720, BlockRamsOfTheLineBufferMeshAndFilters) {
  const platform::Hd720 b("hd720", config(1, 50));
  // 7 memories a channel, 5 lines of 1280 x 16 bits each (1K x 18: 7 blocks), 3 channels.
  EXPECT_EQ(b.line_buffer.blocks(), 3 * 7 * 7);
  EXPECT_EQ(b.mesh_blocks(), 4) << "20 x 12 rectangles x 41 bits, two directions (512 x 36: 2 blocks each)";
  EXPECT_EQ(b.fir_blocks(), 2);
  EXPECT_GT(b.bram_blocks_total(), b.fpga.blocks) << "720p colour does not fit an XC2V1000";
  // Costed the same way, the paper's 256x1024 grey unit takes its Table 2 figure: 20 of 40.
  const models::BramBudget paper = models::paper_bram_budget(b.fpga);
  EXPECT_EQ(paper.line_buffer, 14);
  EXPECT_EQ(paper.mesh, 4);
  EXPECT_EQ(paper.fir_bank, 2);
  EXPECT_EQ(paper.total(), 20);
}

TEST(Hd720, RefusesALineBufferTheMeshDoesNotFit) {
  platform::Hd720Config c = config(1, 50);
  c.line_buffer_lines = 15;
  try {
    platform::Hd720 b("hd720", c);
    FAIL() << "a 15-line buffer was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("needs a line buffer of 27 lines"), std::string::npos) << e.what();
  }
}

// A grey unit (--channels 1): the camera's BGR to BT.601 luma before the line buffer, the core's
// one-channel rows, shown as R = G = B — the core's grey output bit for bit; a third of the
// line buffer and of the multipliers.
TEST(Hd720, GreyUnitIsTheCoresGreyOutputBitExactly) {
  platform::Hd720Config c = config(4, 50);
  c.channels = 1;
  const auto b = run(c);
  EXPECT_EQ(b->sink.underruns(), 0u);
  EXPECT_EQ(b->line_buffer.blocks(), 7 * 7);
  EXPECT_EQ(b->multipliers().total(), 14);
  EXPECT_TRUE(b->multipliers().fits());
  models::FrameSource source("@pattern", {1280, 720}, 16.0 / 9.0);
  const cv::Mat bgr = source.frame(b->sink.frames().back().source_frame);
  cv::Mat grey(bgr.rows, bgr.cols, CV_8UC1);
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const auto& p = bgr.at<cv::Vec3b>(y, x);
      grey.at<std::uint8_t>(y, x) = models::bt601_luma(p[0], p[1], p[2]);
    }
  cv::Mat want;
  cv::Mat planes[] = {b->core->process(grey), b->core->process(grey), b->core->process(grey)};
  cv::merge(planes, 3, want);
  EXPECT_EQ(cv::norm(b->sink.last_image(), want, cv::NORM_INF), 0.0);
}

// The paper's RGB unit, one multiplier a tap in both FIR units and channels: 42 MULT18X18 of the
// XC2V1000's 40 — it does not fit, and says why.
TEST(Hd720, MultipliersOfTheRgbUnitDoNotFitTheDevice) {
  const platform::Hd720 b("hd720", config(1, 50));
  const models::MultiplierCost m = b.multipliers();
  EXPECT_EQ(m.total(), 42);
  EXPECT_EQ(m.device, 40);
  EXPECT_FALSE(m.fits());
  EXPECT_NE(m.reason().find("42 multipliers needed (3 channel(s) x (7 vertical + 7 horizontal))"), std::string::npos)
      << m.reason();
  // Memory by memory, the same blocks as the budget.
  int sum = 0;
  for (const auto& mem : b.memories()) sum += mem.blocks();
  EXPECT_EQ(sum, b.bram().total());
}

// Fewer multipliers, more clocks a pixel: 4 vertical and 4 horizontal a channel take
// ceil(2 x 7 / 4) = 4 clocks, which halves the unit's rate; the pixels are the same.
TEST(Hd720, FewerMultipliersTakeMoreClocksAPixel) {
  platform::Hd720Config c = config(3, 50, 210.0);
  c.v_multipliers = c.h_multipliers = 4;
  const auto b = run(c);
  EXPECT_EQ(b->unit.datapath().initiation_interval(), 4);
  EXPECT_EQ(b->multipliers().total(), 24);
  EXPECT_EQ(b->sink.underruns(), 0u) << "twice the clock holds 720p50 at four clocks a pixel";
  models::FrameSource source("@pattern", {1280, 720}, 16.0 / 9.0);
  EXPECT_EQ(cv::norm(b->sink.last_image(), b->core->process(source.frame(b->sink.frames().back().source_frame)),
                     cv::NORM_INF),
            0.0);
}
