// Whole-board runs of the RC100 platform.  Each test elaborates its own board, so each runs
// in its own process (ctest does that; directly: --gtest_filter=Rc100.<Test>).
#include <gtest/gtest.h>

#include <map>
#include <opencv2/core.hpp>

#include "core/correction.h"
#include "common/checksum.h"
#include "common/luma.h"
#include "lensvp_regs.h"
#include "rc100/rc100.h"

using namespace lensvp;

namespace {

platform::Rc100Config config(int frames, core::InterpVariant v = core::InterpVariant::cache1,
                             models::SwapPolicy swap = models::SwapPolicy::immediate, double clock = 25.175) {
  platform::Rc100Config c;
  c.frames = frames;
  c.interp = v;
  c.swap = swap;
  c.clock_mhz = clock;
  c.correction.k = 0.3;
  return c;
}

std::unique_ptr<platform::Rc100> run(const platform::Rc100Config& c) {
  sc_core::sc_report_handler::set_actions(sc_core::SC_WARNING, sc_core::SC_DO_NOTHING);
  auto b = std::make_unique<platform::Rc100>("rc100", c);
  tlm::tlm_global_quantum::instance().set(b->vga.line_period());
  sc_core::sc_start();
  return b;
}

}  // namespace

TEST(Rc100, OneRowCacheKeepsUpAtThePixelClock) {
  const auto b = run(config(12));
  const auto& frames = b->dac.frames();
  ASSERT_EQ(frames.size(), 12u);
  EXPECT_EQ(b->dac.underruns(), 0u);
  const auto n = b->interp.counters();
  EXPECT_EQ(n.framestore_reads, n.output_pixels) << "exactly one frame-store read per output pixel";
  EXPECT_EQ(n.output_pixels, std::uint64_t(12) * 640 * 480) << "the boot is done before the first vsync";
  EXPECT_NEAR(sc_core::sc_time_stamp().to_seconds(), 12 / 59.94, 1e-3);
  EXPECT_DOUBLE_EQ(b->interp.required_clock_mhz(), 25.175) << "lock-step: the pixel clock itself";
  EXPECT_EQ(b->frame_store.bank_stats(0).conflicts + b->frame_store.bank_stats(1).conflicts, 0u);
}

// Every displayed frame that comes from an input frame is the core's correction of it.
int expect_frames_are_the_cores(const platform::Rc100& b) {
  models::FrameSource source("@pattern");
  const core::MagnificationLut lut;
  core::CorrectionConfig cfg;
  cfg.k = 0.3;
  int compared = 0;
  std::map<int, std::uint64_t> expected;
  for (const auto& f : b.dac.frames()) {
    if (f.source_frame < 0) continue;
    EXPECT_FALSE(f.torn);
    if (!expected.count(f.source_frame)) {
      const cv::Mat in = source.pal_frame(f.source_frame)(models::capture_window(640, 480)).clone();
      const auto want = core::correct_image(in, cfg, core::InterpVariant::cache1, lut);
      expected[f.source_frame] = models::fnv1a64(want.image.data, want.image.total() * want.image.elemSize());
    }
    EXPECT_EQ(f.checksum, expected[f.source_frame]) << "output frame " << f.frame << " from input " << f.source_frame;
    ++compared;
  }
  return compared;
}

TEST(Rc100, DisplayedFramesAreBitIdenticalToTheCore) {
  const auto b = run(config(14, core::InterpVariant::cache1, models::SwapPolicy::vsync));
  EXPECT_GE(expect_frames_are_the_cores(*b), 8);
}

models::FrameDram ddr3_1600() {
  models::FrameDram d;
  d.cfg = dram::preset("ddr3-1600-x16");
  return d;
}

TEST(Rc100, FrameStoreOnDramWithAFifoShowsTheCoresBitsWithoutUnderrun) {
  platform::Rc100Config c = config(14, core::InterpVariant::cache1, models::SwapPolicy::vsync);
  c.frame_dram = ddr3_1600();
  c.output_fifo = 64;
  const auto b = run(c);
  EXPECT_GE(expect_frames_are_the_cores(*b), 8);
  EXPECT_EQ(b->dac.underruns(), 0u) << "the horizontal blanking absorbs the refreshes";
  ASSERT_NE(b->frame_store.dram(), nullptr);
  EXPECT_GT(b->frame_store.dram()->late_lines(), 0u) << "lines the DRAM made late, caught up by the FIFO";
}

TEST(Rc100, FrameStoreOnDramInLockStepIsLateAtEveryRefreshAndCountsItsBytes) {
  platform::Rc100Config c = config(3);
  c.frame_dram = ddr3_1600();
  const auto b = run(c);
  const models::DramBanks& d = *b->frame_store.dram();
  // A DDR3-1600 refreshes every 7.8 us for 260 ns: every 31.8 us line meets one, and scan-locked
  // reads one closed-row latency ahead of their pixels have no slack to hide it.
  EXPECT_EQ(d.late_lines(), d.lines());
  EXPECT_GT(b->dac.underruns(), 0u);
  const auto n = b->interp.counters();
  const dram::DramStats& s = d.stats();
  EXPECT_EQ(s.ports[models::DramBanks::kReader].bytes_read,
            3 * (n.framestore_reads + n.blanking_reads + n.priming_reads)) << "one pixel a read";
  const std::uint64_t pixels_written =
      b->frame_store.bank_stats(0).pixels_written + b->frame_store.bank_stats(1).pixels_written;
  EXPECT_EQ(s.ports[models::DramBanks::kWriter].bytes_written, 3 * pixels_written);
  EXPECT_GE(pixels_written, b->decoder.frames_written() * 640ull * 480) << "(and the frame the run ended in)";
  EXPECT_EQ(b->frame_store.bank_stats(0).busy_cycles + b->frame_store.bank_stats(1).busy_cycles, 0u)
      << "no SRAM port is booked";
}

TEST(Rc100, FourReadInterpolatorCannotKeepUpOnSinglePortSram) {
  const auto b = run(config(4, core::InterpVariant::four));
  // Lock-step at the pixel clock: only each line's first pixel is on time.
  for (const auto& f : b->dac.frames()) EXPECT_EQ(f.underruns, 639u * 480) << "frame " << f.frame;
  // Four reads a pixel on one port: four clocks a pixel at the pixel rate.
  EXPECT_DOUBLE_EQ(b->interp.required_clock_mhz(), 4 * 25.175);
  EXPECT_EQ(b->interp.counters().framestore_reads, 4 * b->interp.counters().output_pixels);
}

TEST(Rc100, FourReadInterpolatorKeepsUpAtTheClockItNeeds) {
  const auto b = run(config(4, core::InterpVariant::four, models::SwapPolicy::immediate, 4 * 25.175));
  EXPECT_EQ(b->path.clocks_per_pixel, 4);
  EXPECT_DOUBLE_EQ(b->vga.pixel_clock.mhz, 25.175) << "the DAC's clock: the core clock / 4";
  EXPECT_EQ(b->dac.underruns(), 0u);
}

TEST(Rc100, FourReadInterpolatorFallsShortAtThreeClocksAPixel) {
  const auto b = run(config(2, core::InterpVariant::four, models::SwapPolicy::immediate, 3 * 25.175));
  for (const auto& f : b->dac.frames()) EXPECT_GT(f.underruns, 600u * 480) << "frame " << f.frame;
}

TEST(Rc100, ImmediateSwapTearsAndShowsEachInputFrameTwoOrThreeTimesInOrder) {
  const auto b = run(config(40));
  int torn = 0;
  std::map<int, int> shown;
  int last = -1;
  for (const auto& f : b->dac.frames()) {
    torn += f.torn;
    if (f.source_frame < 0) continue;
    EXPECT_GE(f.source_frame, last) << "in order";
    last = f.source_frame;
    ++shown[f.source_frame];
  }
  EXPECT_GT(torn, 0) << "swapping mid-scan tears";
  // The registers count what the decoder and the display told them over their wires.
  EXPECT_EQ(b->regs.peek(LENSVP_REG_TORN_FRAMES), std::uint32_t(torn));
  EXPECT_EQ(b->regs.peek(LENSVP_REG_OUT_FRAMES), b->dac.frames().size());
  EXPECT_EQ(b->regs.peek(LENSVP_REG_IN_FRAMES), std::uint32_t(b->decoder.frames_written()));
  ASSERT_GE(shown.size(), 10u);
  for (auto [src, times] : shown) {
    if (src == shown.begin()->first || src == shown.rbegin()->first) continue;  // cut by the run's ends
    EXPECT_GE(times, 2) << "input " << src;
    EXPECT_LE(times, 3) << "input " << src;
  }
}

TEST(Rc100, VsyncSwapNeverTearsAndCostsDroppedInputFrames) {
  const auto b = run(config(40, core::InterpVariant::cache1, models::SwapPolicy::vsync));
  for (const auto& f : b->dac.frames()) EXPECT_FALSE(f.torn) << "frame " << f.frame;
  EXPECT_GT(b->decoder.frames_dropped(), 0);
  EXPECT_EQ(b->dac.underruns(), 0u);
  // The decoder's drops reach DROPPED_FRAMES (its wire to the registers), none tore.
  EXPECT_EQ(b->regs.peek(LENSVP_REG_DROPPED_FRAMES), std::uint32_t(b->decoder.frames_dropped()));
  EXPECT_EQ(b->regs.peek(LENSVP_REG_TORN_FRAMES), 0u);
  // The pipeline latched CTRL.SWAP = vsync (the boot wrote it) and set the frame store's policy.
  EXPECT_EQ(b->frame_store.policy(), models::SwapPolicy::vsync);
}

// A grey board (--channels 1): the decoder keeps the luma (BT.601, common/luma.h), one byte a
// pixel through the SRAM, the row cache and the DAC; what it shows is the core's correction
// of that grey picture, bit for bit.
TEST(Rc100, GreyBoardShowsTheCoresCorrectionOfTheLuma) {
  platform::Rc100Config c = config(10, core::InterpVariant::cache1, models::SwapPolicy::vsync);
  c.channels = 1;
  const auto b = run(c);
  models::FrameSource source("@pattern");
  const core::MagnificationLut lut;
  core::CorrectionConfig cfg;
  cfg.k = 0.3;
  int compared = 0;
  for (const auto& f : b->dac.frames()) {
    if (f.source_frame < 0) continue;
    const cv::Mat bgr = source.pal_frame(f.source_frame)(models::capture_window(640, 480)).clone();
    cv::Mat grey(bgr.rows, bgr.cols, CV_8UC1);
    for (int y = 0; y < bgr.rows; ++y)
      for (int x = 0; x < bgr.cols; ++x) {
        const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
        grey.at<std::uint8_t>(y, x) = models::bt601_luma(p[0], p[1], p[2]);
      }
    const auto want = core::correct_image(grey, cfg, core::InterpVariant::cache1, lut);
    EXPECT_EQ(f.checksum, models::fnv1a64(want.image.data, want.image.total())) << "output frame " << f.frame;
    ++compared;
  }
  EXPECT_GE(compared, 5);
  EXPECT_EQ(b->dac.underruns(), 0u);
  EXPECT_EQ(b->dac.last_image().channels(), 1);
}

// The paper's Table 1 block RAMs: the grey board with the one-row cache is them (correction 1,
// interpolation 3); the BGR board's row cache is wider than the paper's 3 blocks can hold.
TEST(Rc100, GreyBoardReproducesThePapersTable1BlockRams) {
  platform::Rc100Config c = config(1);
  c.channels = 1;
  const platform::Rc100 grey("rc100", c);
  EXPECT_EQ(grey.lut_ram.blocks(), 1);
  EXPECT_EQ(grey.interp.bram_blocks(), 3) << "640 entries x (8-bit grey + y-offset bit): 3 blocks of 1024 x 4";
}

TEST(Rc100, BlockRamsPerModel) {
  const platform::Rc100 b("rc100", config(1));
  EXPECT_EQ(b.lut_ram.blocks(), 1) << "256 x 16 bits: one 4-Kbit block, as the paper's Table 1";
  EXPECT_EQ(b.interp.bram_blocks(), 6) << "640 entries x (24-bit RGB + y-offset bit)";
}
