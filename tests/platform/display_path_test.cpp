// The display path of both boards against whole-board simulations: the clock a configuration
// is reported to need is the edge between no underrun and underruns, for each interpolator and
// output-FIFO depth.  Each point is a board simulated in a child process of its own (SystemC
// elaborates once per process; this process never elaborates), so one test can run several.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>

#include "hd720/hd720.h"
#include "rc100/rc100.h"
#include "support/in_child.h"

using namespace lensvp;

namespace {

struct Outcome {
  std::uint64_t underruns = 0;
  double required_mhz = 0;
  int max_fill = 0;
  bool refused = false;
};

// A point in a child process; a refused configuration comes back as `refused`.
Outcome in_child(const std::function<Outcome()>& simulate) {
  return test::in_child<Outcome>([&] {
    try {
      return simulate();
    } catch (const std::invalid_argument&) {
      Outcome o;
      o.refused = true;
      return o;
    }
  });
}

Outcome rc100(core::InterpVariant v, double mhz, int fifo, int frames = 3) {
  return in_child([=] {
    platform::Rc100Config c;
    c.frames = frames;
    c.interp = v;
    c.clock_mhz = mhz;
    c.output_fifo = fifo;
    c.correction.k = 0.3;
    sc_core::sc_report_handler::set_actions(sc_core::SC_WARNING, sc_core::SC_DO_NOTHING);
    platform::Rc100 b("rc100", c);
    tlm::tlm_global_quantum::instance().set(b.vga.line_period());
    sc_core::sc_start();
    return Outcome{b.dac.underruns(), b.interp.required_clock_mhz(), b.fifo ? b.fifo->max_fill() : 0, false};
  });
}

constexpr double kEdge = 2 * models::kRequiredClockTolerance;

// At the reported clock (just above) nothing underruns; just below, pixels do.
void expect_edge(core::InterpVariant v, int fifo, double probe_mhz) {
  const Outcome probe = rc100(v, probe_mhz, fifo);
  ASSERT_FALSE(probe.refused);
  const double need = probe.required_mhz;
  std::printf("rc100 %s, output FIFO %d: required %.3f MHz\n", core::to_string(v), fifo, need);
  const Outcome above = rc100(v, need * (1 + kEdge), fifo), below = rc100(v, need * (1 - kEdge), fifo);
  EXPECT_EQ(above.underruns, 0u) << core::to_string(v) << " FIFO " << fifo << " at " << need * (1 + kEdge);
  EXPECT_GT(below.underruns, 0u) << core::to_string(v) << " FIFO " << fifo << " at " << need * (1 - kEdge);
  EXPECT_NEAR(above.required_mhz, need, need * models::kRequiredClockTolerance) << "the demand is the clock's";
}

}  // namespace

TEST(Rc100DisplayPath, WithoutAFifoACoreClockOffThePixelClockIsRefused) {
  EXPECT_TRUE(rc100(core::InterpVariant::cache1, 21.0, 0).refused);
  EXPECT_TRUE(rc100(core::InterpVariant::four, 85.0, 0).refused);
  try {
    models::display_path(21.0, 25.175, 0, "interpolation unit");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--output-fifo"), std::string::npos) << e.what();
  }
}

TEST(Rc100DisplayPath, OneRowCacheInLockStepNeedsThePixelClock) {
  const Outcome at1 = rc100(core::InterpVariant::cache1, 25.175, 0), at2 = rc100(core::InterpVariant::cache1, 50.35, 0);
  EXPECT_EQ(at1.underruns, 0u);
  EXPECT_EQ(at2.underruns, 0u);
  EXPECT_DOUBLE_EQ(at1.required_mhz, 25.175);
  EXPECT_DOUBLE_EQ(at2.required_mhz, 25.175) << "two clocks a pixel: one is idle";
}

TEST(Rc100DisplayPath, OneRowCacheNeedsLessClockTheDeeperTheFifo) {
  const double d64 = rc100(core::InterpVariant::cache1, 25.175, 64).required_mhz;
  const double d256 = rc100(core::InterpVariant::cache1, 25.175, 256).required_mhz;
  const double d1024 = rc100(core::InterpVariant::cache1, 25.175, 1024).required_mhz;
  EXPECT_LT(d64, 25.175);
  EXPECT_GT(d64, d256);
  EXPECT_GT(d256, d1024);
  // Towards the line's average demand: (4 loads + 640 pixels) clocks a line of 800 pixel clocks.
  EXPECT_GT(d1024, (4.0 + 640) / 800 * 25.175 - 0.2);
  EXPECT_LT(d1024, 20.57);
}

TEST(Rc100DisplayPath, TheFifoRunsFullAndCostsBlockRams) {
  const Outcome o = rc100(core::InterpVariant::cache1, 25.175, 256);
  EXPECT_EQ(o.underruns, 0u);
  EXPECT_EQ(o.max_fill, 256) << "a unit faster than the display fills the FIFO and is held by it";
  EXPECT_EQ(models::blocks_for(models::spartan2_xc2s200(), 256, 24).blocks, 2) << "256 x 16 twice for 24 bits";
  EXPECT_EQ(models::blocks_for(models::spartan2_xc2s200(), 1024, 24).blocks, 6);
}

TEST(Rc100DisplayPath, RequiredClockIsTheEdgeForTheOneRowCache) {
  for (int fifo : {64, 256, 1024}) expect_edge(core::InterpVariant::cache1, fifo, 25.175);
}

TEST(Rc100DisplayPath, RequiredClockIsTheEdgeForTheTwoRowCache) {
  for (int fifo : {64, 1024}) expect_edge(core::InterpVariant::cache2, fifo, 25.175);
}

TEST(Rc100DisplayPath, RequiredClockIsTheEdgeForFourReads) {
  for (int fifo : {64, 1024}) expect_edge(core::InterpVariant::four, fifo, 100.0);
}
