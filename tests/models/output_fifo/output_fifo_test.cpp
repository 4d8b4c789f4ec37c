// The output FIFO: its timing (FifoTiming, plain C++: back-pressure, the synchronisers,
// underflow, occupancy) and the SystemC module between a producer and the VGA DAC.
#include <cmath>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include <hwy/highway.h>

#include "common/late_pixels.h"
#include "common/pixel_times.h"
#include "output_fifo/display_path.h"
#include "output_fifo/output_fifo.h"
#include "support/test_initiator.h"
#include "vga_dac/vga_dac.h"

namespace lensvp::models {
namespace {

// 8 pixels a row, one every 100 ps from 1000 ps; rows 10000 ps apart.
DisplayRaster small_raster() {
  DisplayRaster r;
  r.row0_ps = 1000;
  r.line_ps = 10000;
  r.pixel_ps = 100;
  r.width = 8;
  r.height = 4;
  return r;
}

struct Line {
  std::vector<double> exit, ready = std::vector<double>(8);
  double hold = 0;
};

Line push(FifoTiming& f, int row, double first, double step) {
  Line l;
  for (int x = 0; x < 8; ++x) l.exit.push_back(first + step * x);
  l.hold = f.push_line(row, l.exit.data(), 8, l.ready.data());
  return l;
}

TEST(FifoTiming, AnEmptyFifoCostsTheWritePointersSynchroniser) {
  FifoTiming f(16, 50, small_raster());
  f.begin_frame();
  const Line l = push(f, 0, 700, 100);  // 3 pixels ahead of the display
  EXPECT_EQ(l.hold, 0.0);
  for (int x = 0; x < 8; ++x) EXPECT_DOUBLE_EQ(l.ready[std::size_t(x)], l.exit[std::size_t(x)] + 2 * 100) << x;
  EXPECT_EQ(f.max_fill(), 3) << "written 300 ps before it is read: three held at once";
  EXPECT_DOUBLE_EQ(f.empty_latency_ps(), 200);
}

TEST(FifoTiming, AFullFifoHoldsTheProducerUntilASlotIsRead) {
  // Producer infinitely fast; depth 4: pixel p waits for pixel p-4 to be read (at 1000 +
  // 100(p-4)) and the full flag's synchroniser (2 write clocks, 100 ps).
  FifoTiming f(4, 50, small_raster());
  f.begin_frame();
  const Line l = push(f, 0, 0, 0);
  for (int x = 0; x < 4; ++x) EXPECT_DOUBLE_EQ(l.ready[std::size_t(x)], 200) << x;
  for (int x = 4; x < 8; ++x) EXPECT_DOUBLE_EQ(l.ready[std::size_t(x)], 1000 + 100 * (x - 4) + 100 + 200) << x;
  EXPECT_DOUBLE_EQ(l.hold, 1000 + 300 + 100) << "the producer's stall over the line";
  EXPECT_EQ(f.max_fill(), 4);
  EXPECT_DOUBLE_EQ(f.backpressure_ps(), l.hold);
  for (int x = 0; x < 8; ++x) EXPECT_LE(l.ready[std::size_t(x)], 1000 + 100 * x) << "on time, " << x;
}

TEST(FifoTiming, TheLineFillRangeIsTheFewestBeforeAWriteAndTheMostAfterOneAndChangesNoTiming) {
  // As above (depth 4, an infinitely fast producer): row 0 goes into an empty FIFO (0 held
  // before its first pixel) and fills it (4); later rows find it part full.
  FifoTiming tracked(4, 50, small_raster()), plain(4, 50, small_raster());
  tracked.track_line_fill(true);
  tracked.begin_frame(), plain.begin_frame();
  const Line a = push(tracked, 0, 0, 0), b = push(plain, 0, 0, 0);
  EXPECT_EQ(tracked.line_fill_range(), std::make_pair(0, 4));
  EXPECT_EQ(a.ready, b.ready);
  for (int row = 1; row < 4; ++row) {
    const Line c = push(tracked, row, 10000.0 * row - 3000, 50), d = push(plain, row, 10000.0 * row - 3000, 50);
    EXPECT_EQ(c.ready, d.ready) << "the same timing with the fill tracked, row " << row;
    EXPECT_EQ(c.hold, d.hold) << row;
    const auto [least, most] = tracked.line_fill_range();
    EXPECT_LE(least, tracked.fill_after_last_line()) << row;
    EXPECT_LE(tracked.fill_after_last_line(), most) << row;
    EXPECT_LE(most, 4) << row;
  }
  EXPECT_EQ(plain.line_fill_range(), std::make_pair(0, 0)) << "untracked: not followed";
}

TEST(FifoTiming, TheFillLogIsEveryWriteAndReadInTimeOrderAndChangesNoTiming) {
  // Depth 4, an infinitely fast producer on row 0 (it fills the FIFO), then rows in time: the
  // log steps by one pixel at a time, never past the depth, and the frame's drain empties it.
  std::vector<FifoTiming::FillChange> log;
  FifoTiming logged(4, 50, small_raster()), plain(4, 50, small_raster());
  logged.log_fill(&log);
  logged.begin_frame(), plain.begin_frame();
  for (int row = 0; row < 4; ++row) {
    const double start = row ? 10000.0 * row - 3000 : 0, step = row ? 50 : 0;
    const Line a = push(logged, row, start, step), b = push(plain, row, start, step);
    EXPECT_EQ(a.ready, b.ready) << "the same timing with the fill logged, row " << row;
  }
  logged.drain_fill_log();
  ASSERT_EQ(log.size(), 2u * 4 * 8) << "a write and a read a pixel";
  int fill = 0, most = 0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    if (i) {
      EXPECT_LE(log[i - 1].at_ps, log[i].at_ps) << "in time order, change " << i;
    }
    EXPECT_EQ(std::abs(log[i].fill - fill), 1) << "one pixel in or out, change " << i;
    fill = log[i].fill;
    most = std::max(most, fill);
    EXPECT_GE(fill, 0);
    EXPECT_LE(fill, 4);
  }
  EXPECT_EQ(fill, 0) << "drained at the frame's end";
  EXPECT_EQ(most, logged.max_fill());
}

TEST(FifoTiming, TooShallowForTheSynchronisersRoundTripIsLate) {
  // Depth 2 and a 300 ps round trip through both synchronisers at 100 ps a pixel: late.
  FifoTiming f(2, 50, small_raster());
  f.begin_frame();
  const Line l = push(f, 0, 0, 0);
  EXPECT_GT(l.ready[7], 1000 + 100 * 7);
}

TEST(FifoTiming, ALatePixelFreesItsSlotWhenItArrivesAndTheNextRowSeesThePreviousOne) {
  FifoTiming f(4, 50, small_raster());
  f.begin_frame();
  const Line late = push(f, 0, 1500, 100);  // every pixel 700 ps after its display time
  for (int x = 0; x < 8; ++x) EXPECT_GT(late.ready[std::size_t(x)], 1000 + 100 * x);
  // Row 1 all at once: pixel 0 of row 1 (p = 8) waits for pixel 4 of row 0, read (dropped) at
  // its late arrival 1500 + 400 + 200.
  const Line next = push(f, 1, 0, 0);
  EXPECT_DOUBLE_EQ(next.ready[0], 2100 + 100 + 200);
  f.begin_frame();
  const Line fresh = push(f, 1, 0, 0);
  EXPECT_DOUBLE_EQ(fresh.ready[0], 200) << "a new frame starts empty";
}

// The timing written out one pixel at a time (fifo_timing.h's definition), with nothing done
// in blocks: FifoTiming must give the same bits whatever the producer does.
class PixelByPixel {
 public:
  PixelByPixel(int depth, double write_clock_ps, DisplayRaster raster)
      : depth_(depth), write_sync_(FifoTiming::kSyncClocks * write_clock_ps), raster_(raster) {
    std::size_t ring = 1;
    while (ring < std::size_t(depth) + 1) ring <<= 1;
    read_at_.assign(ring, 0.0);
  }
  void begin_frame() { first_ = -1; }
  double push_line(int row, const double* exit, int n, double* ready_ps) {
    const std::int64_t mask = std::int64_t(read_at_.size()) - 1;
    const double sync_read = double(FifoTiming::kSyncClocks) * raster_.pixel_ps;
    std::int64_t p = std::int64_t(row) * raster_.width;
    if (first_ < 0) first_ = p;
    double hold = 0;
    for (int x = 0; x < n; ++x, ++p) {
      double write = exit[x] + hold;
      if (p - depth_ >= first_) {
        const double free = read_at_[std::size_t((p - depth_) & mask)] + write_sync_;
        if (free > write) {
          hold += free - write;
          write = free;
        }
      }
      const double ready = write + sync_read;
      ready_ps[x] = ready;
      const double shown = raster_.row0_ps + double(row) * raster_.line_ps + double(x) * raster_.pixel_ps;
      read_at_[std::size_t(p & mask)] = shown > ready ? shown : ready;
    }
    return hold;
  }

 private:
  int depth_;
  double write_sync_;
  DisplayRaster raster_;
  std::vector<double> read_at_;
  std::int64_t first_ = -1;
};

// Every SIMD target this build compiled and this CPU runs (pixel_times.cpp), then the best again.
template <class F>
void on_every_target(F&& check) {
  for (std::int64_t t : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(t);
    SCOPED_TRACE(std::string("target ") + hwy::TargetName(t));
    check();
  }
  hwy::SetSupportedTargetsForTest(0);
}

TEST(LatePixels, CountedInSimdAsPixelByPixel) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-40.0, 40.0);
  on_every_target([&] {
    for (int width : {1, 3, 8, 17, 640, 1280}) {
      std::vector<double> ready(static_cast<std::size_t>(width));
      const double pixel = 1e6 / 74.25;  // inexact products: a fused multiply-add would round differently
      for (int x = 0; x < width; ++x) ready[std::size_t(x)] = pixel * x + u(rng) + (x % 97 == 5 ? 1e4 : 0.0);
      // Around the tolerance: some pixels exactly at -1.5 ps of slack.
      ready[std::size_t(width / 2)] = pixel * (width / 2) + 1.5;
      const sc_core::sc_time first = sc_core::sc_time(1000, sc_core::SC_PS);
      const LatePixels l = late_pixels(first, ready.data(), first, pixel, width);
      std::uint64_t count = 0;
      int first_late = -1;
      for (int x = 0; x < width; ++x)
        if (0.0 + pixel * x - ready[std::size_t(x)] < -LatePixels::kTolerancePs) {
          if (first_late < 0) first_late = x;
          ++count;
        }
      EXPECT_EQ(l.count, count) << "width " << width;
      EXPECT_EQ(l.first, first_late) << "width " << width;
    }
  });
}

TEST(PixelTimes, LineTimesAndShiftsAsPixelByPixel) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1e7);
  on_every_target([&] {
    for (int n : {1, 5, 8, 13, 1280}) {
      std::vector<double> offsets(static_cast<std::size_t>(n)), a(offsets.size()), b(offsets.size());
      for (double& o : offsets) o = u(rng);
      const double first = u(rng), step = 19047.619047619;
      pixel_times::line_times(first, step, nullptr, n, a.data());
      for (int x = 0; x < n; ++x) b[std::size_t(x)] = first + step * x;
      EXPECT_EQ(a, b);
      pixel_times::line_times(first, step, offsets.data(), n, a.data());
      for (int x = 0; x < n; ++x) b[std::size_t(x)] = first + offsets[std::size_t(x)];
      EXPECT_EQ(a, b);
      pixel_times::subtract(a.data(), first / 3, n);
      for (double& v : b) v -= first / 3;
      EXPECT_EQ(a, b);
    }
  });
}

TEST(FifoTiming, BlocksOfPixelsTimeExactlyAsOneByOne) {
  // A 720p-like line (1280 active of 1650 pixel periods), producers faster and slower than
  // the display, with jitter (pixels bunched and spread), FIFOs shallower and deeper than a line.
  DisplayRaster r;
  r.row0_ps = 5000;
  r.pixel_ps = 1e6 / 74.25;  // inexact products: a fused multiply-add would round differently
  r.line_ps = 1650 * r.pixel_ps;
  r.width = 1280;
  r.height = 24;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(0.0, 1.0);
  on_every_target([&] {
  for (int depth : {1, 7, 8, 13, 64, 512, 2000})
    for (double interval : {9523.8, 12000.0, 19047.6}) {
      SCOPED_TRACE("depth " + std::to_string(depth) + " interval " + std::to_string(interval));
      FifoTiming fast(depth, 9523.8, r);
      PixelByPixel slow(depth, 9523.8, r);
      std::vector<double> exit(std::size_t(r.width)), a(exit.size()), b(exit.size());
      for (int frame = 0; frame < 2; ++frame) {
        fast.begin_frame();
        slow.begin_frame();
        double t = 1000;
        for (int row = 0; row < r.height; ++row) {
          for (int x = 0; x < r.width; ++x) {
            t += interval * (row % 5 == 3 ? 2 * jitter(rng) : 1.0);
            exit[std::size_t(x)] = t;
          }
          const double ha = fast.push_line(row, exit.data(), r.width, a.data());
          const double hb = slow.push_line(row, exit.data(), r.width, b.data());
          ASSERT_EQ(ha, hb) << "frame " << frame << " row " << row;
          ASSERT_EQ(a, b) << "frame " << frame << " row " << row;
          t = std::max(t, r.row0_ps + (row + 1) * r.line_ps - 400 * interval) + ha;
        }
      }
    }
  });
}

TEST(DisplayPath, LockStepNeedsAWholeMultipleOfThePixelClock) {
  EXPECT_EQ(clock_multiple(25.175, 25.175), 1);
  EXPECT_EQ(clock_multiple(100.7, 25.175), 4);
  EXPECT_EQ(clock_multiple(148.5, 74.25), 2);
  EXPECT_EQ(clock_multiple(21.0, 25.175), 0);
  EXPECT_EQ(clock_multiple(25.2, 25.175), 0);
  EXPECT_EQ(display_path(100.7, 25.175, 0, "unit").clocks_per_pixel, 4);
  EXPECT_FALSE(display_path(21.0, 25.175, 64, "unit").lockstep()) << "a FIFO takes any clock";
  EXPECT_THROW(display_path(21.0, 25.175, 0, "unit"), std::invalid_argument);
  EXPECT_THROW(display_path(25.175, 25.175, -1, "unit"), std::invalid_argument);
  // Bisection to the tolerance: the edge of a step function.
  const double edge = lowest_clock_mhz([](double f) { return f >= 37.25; }, 1.0, 100.0, 1e-4);
  EXPECT_GE(edge, 37.25);
  EXPECT_LT(edge, 37.25 * (1 + 1e-4));
  EXPECT_EQ(lowest_clock_mhz([](double) { return false; }, 1.0, 100.0, 1e-4), 0.0);
}

// The module: a producer in the unit's place sends rows at a rate; the DAC judges them.
struct Bench {
  VgaTiming vga;
  Clock core{"core", 50.0};
  OutputFifo fifo;
  VgaDac dac;
  test::TestInitiator unit{"unit"};
  explicit Bench(int depth)
      : fifo("fifo", depth, 3, core, display_raster(vga), vga.frame_period(), spartan2_xc2s200()), dac("dac", vga, 3) {
    unit.socket.bind(fifo.in);
    fifo.out.bind(dac.in);
    sc_core::sc_report_handler::set_actions("lensvp/vga_dac", sc_core::SC_WARNING, sc_core::SC_DO_NOTHING);
  }
  // Row y leaves the unit from `first` on, a pixel every interval_ps; returns the extension.
  ScanlineExt row(int y, sc_core::sc_time first, double interval_ps) {
    std::vector<std::uint8_t> px(640 * 3, std::uint8_t(y));
    ScanlineExt e;
    e.frame = 0;
    e.row = y;
    e.first_ready = first;
    e.pixel_interval_ps = interval_ps;
    tlm::tlm_generic_payload gp;
    gp.set_command(tlm::TLM_WRITE_COMMAND);
    gp.set_data_ptr(px.data());
    gp.set_data_length(unsigned(px.size()));
    gp.set_streaming_width(unsigned(px.size()));
    gp.set_extension(&e);
    sc_core::sc_time d;
    unit.socket->b_transport(gp, d);
    gp.clear_extension(&e);
    EXPECT_TRUE(gp.is_response_ok());
    return e;
  }
};

TEST(OutputFifo, AFastProducerIsHeldBackAndNothingUnderruns) {
  Bench b(64);
  ScanlineExt e;
  b.unit.body = [&](test::TestInitiator&) {
    // Two pixels a pixel clock, from the start of the row's blanking: 64 pixels ahead at most.
    e = b.row(0, b.vga.line_start(0, 0), 1e6 / 25.175 / 2);
  };
  sc_core::sc_start();
  EXPECT_EQ(b.dac.underruns(), 0u);
  EXPECT_EQ(b.fifo.max_fill(), 64);
  EXPECT_GT(e.backpressure, sc_core::SC_ZERO_TIME) << "the producer is told how long it was held";
  // Counted in whole core clocks: the clock edges the line's hold covers (50 MHz: 20 ns each).
  const double held_clocks = e.backpressure.to_seconds() * 50e6;
  EXPECT_EQ(b.fifo.backpressure_cycles(), std::uint64_t(std::ceil(held_clocks - 1e-9)));
  EXPECT_GT(double(b.fifo.backpressure_cycles()), held_clocks - 1e-9);
  EXPECT_EQ(b.fifo.bram_blocks(), 2) << "64 x 24 bits: two 256 x 16 Spartan-II blocks";
}

TEST(OutputFifo, ASlowProducerUnderflowsAndTheDacCountsIt) {
  Bench b(64);
  b.unit.body = [&](test::TestInitiator&) {
    // Half a pixel a pixel clock, starting 64 pixels early: pixel x is readable at
    // (-64 + 2x + 2 synchroniser clocks) pixel clocks from its display time, late once x > 62.
    b.row(0, b.vga.pixel_time(0, 0, 0) - b.vga.pixel_clock.cycles(64), 2e6 / 25.175);
  };
  sc_core::sc_start();
  EXPECT_EQ(b.dac.underruns(), 640u - 63);
}

}  // namespace
}  // namespace lensvp::models
