// InterpolationUnit driven directly: a stimulus in the distortion pipeline's place sends
// scanlines of coordinates (the core's DistortionPipeline) at their horizontal blanking, the
// unit reads a frame store by DMI and books its port, the VgaDac shows the result.  Checks
// the pixels against the core, the read counts, the line schedule in time, port waits,
// the disabled path, where the pixels came from, and which variants keep up at which clock.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>
#include <systemc>
#include <tlm>

#include "common/scanline.h"
#include "common/tie_off.h"
#include "core/correction.h"
#include "frame_store/frame_store.h"
#include "interp_cache/interp_unit.h"
#include "output_fifo/output_fifo.h"
#include "support/test_initiator.h"
#include "vga_dac/vga_dac.h"

namespace lensvp::models {
namespace {

using sc_core::sc_time;
using Initiator = test::TestInitiator;
constexpr int kW = 640, kH = 480;
constexpr std::uint64_t kPixels = std::uint64_t(kW) * kH;
constexpr int kStages = 5;  // the distortion pipeline's latency before a line's coordinates arrive
constexpr int kBank = 1;    // the read bank of a fresh frame store

::testing::AssertionResult near(const sc_time& a, const sc_time& b, double tol_ps = 2.0) {
  const double d = (a.to_seconds() - b.to_seconds()) * 1e12;
  if (d <= tol_ps && d >= -tol_ps) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << a << " vs " << b << ": " << d << " ps apart";
}

std::uint64_t checksum(const cv::Mat& m) { return fnv1a64(m.data, m.total() * m.elemSize()); }

core::CorrectionConfig correction() {
  core::CorrectionConfig c;
  c.width = kW;
  c.height = kH;
  c.k = 0.3;
  return c;
}

// Lock-step (no FIFO): the display's pixel clock is the core clock / N.
VgaTiming vga_for(double mhz, const DisplayPath& path) {
  VgaTiming v;
  if (path.lockstep()) v.pixel_clock.mhz = mhz / path.clocks_per_pixel;
  return v;
}

struct Bench {
  Clock core_clock;
  DisplayPath path;
  VgaTiming vga;
  FrameStore store;
  VgaDac dac;
  InterpolationUnit interp;
  std::unique_ptr<OutputFifo> fifo;
  Initiator scan{"scan"};        // in the distortion pipeline's place
  Initiator decoder{"decoder"};  // on the frame store's write port
  std::vector<std::unique_ptr<TieOff>> ties;
  cv::Mat picture = core::test_pattern(kW, kH, 3, 0);
  const core::MagnificationLut lut;
  const core::PipelineParams params = core::make_pipeline_params(correction());
  core::DistortionPipeline pipe{params, lut.table().data()};
  std::vector<core::Coord> coords = std::vector<core::Coord>(kW);

  // fifo_depth 0: lock-step, mhz a whole multiple of 25.175 (display_path refuses others).
  explicit Bench(core::InterpVariant v, double mhz = 25.175, int fifo_depth = 0)
      : core_clock{"core", mhz},
        path(display_path(mhz, 25.175, fifo_depth, "interpolation unit")),
        vga(vga_for(mhz, path)),
        store("store", kW, kH, 3, core_clock, SwapPolicy::immediate),
        dac("dac", vga, 3),
        interp("interp", core_clock, vga, store, v, spartan2_xc2s200(), path) {
    scan.socket.bind(interp.coords_in);
    interp.frame_read.bind(store.read_port);
    if (path.lockstep()) {
      interp.pixels_out.bind(dac.in);
    } else {
      fifo = std::make_unique<OutputFifo>("fifo", fifo_depth, 3, core_clock, display_raster(vga), vga.frame_period(),
                                          spartan2_xc2s200());
      interp.pixels_out.bind(fifo->in);
      fifo->out.bind(dac.in);
    }
    decoder.socket.bind(store.write_port);
    for (auto& ram : interp.cache_rams()) {
      tie(ram->port_a);
      tie(ram->port_b);
    }
    // The picture in the read bank (untimed), before anything runs.
    decoder.body = [this](Initiator& i) { load(i); };
    sc_core::sc_report_handler::set_actions(sc_core::SC_WARNING, sc_core::SC_DO_NOTHING);
  }
  void tie(tlm::tlm_target_socket<>& port) {
    ties.push_back(std::make_unique<TieOff>(sc_core::sc_gen_unique_name("tie_off")));
    ties.back()->socket.bind(port);
  }
  void load(Initiator& i) {
    const unsigned n = unsigned(picture.total() * picture.elemSize());
    EXPECT_EQ(i.debug(tlm::TLM_WRITE_COMMAND, kBank * FrameStore::kBankStride, picture.data, n), n);
  }
  sc_time tclk() const { return core_clock.period(); }

  // Sends output row `row` of frame f (-1: the priming pass of row 0) at the start of its
  // horizontal blanking (priming: two lines before row 0), as the pipeline does — through a
  // FIFO, as soon as the unit said it is free; returns the extension as the unit and the DAC
  // left it.
  sc_time next_free;
  ScanlineExt line(Initiator& i, int f, int row, int bank = kBank) {
    ScanlineExt ext;
    ext.frame = f;
    ext.row = row;
    ext.bank = bank;
    ext.start = row < 0 ? vga.line_start(f, 0) - vga.line_period() * 2.0 : vga.line_start(f, row);
    if (!path.lockstep() && row >= 0) ext.start = next_free;
    pipe.scanline(row < 0 ? 0 : row, coords.data());
    sc_core::wait(ext.start - sc_core::sc_time_stamp());
    tlm::tlm_generic_payload gp;
    gp.set_command(tlm::TLM_WRITE_COMMAND);
    gp.set_address(std::uint64_t(row < 0 ? 0 : row));
    gp.set_data_ptr(reinterpret_cast<unsigned char*>(coords.data()));
    gp.set_data_length(unsigned(coords.size() * sizeof(core::Coord)));
    gp.set_streaming_width(gp.get_data_length());
    gp.set_extension(&ext);
    sc_time delay;
    i.socket->b_transport(gp, delay);
    gp.clear_extension(&ext);
    next_free = sc_core::sc_time_stamp() + delay;
    EXPECT_TRUE(gp.is_response_ok()) << "row " << row;
    return ext;
  }
  // A whole frame: priming, every row, end of frame after the last active pixel.
  void frame(Initiator& i, int f) {
    line(i, f, -1);
    for (int y = 0; y < kH; ++y) line(i, f, y);
    const sc_time end = vga.pixel_time(f, kH - 1, kW - 1) + vga.pixel_clock.period();
    if (end > sc_core::sc_time_stamp()) sc_core::wait(end - sc_core::sc_time_stamp());
    dac.end_frame(f);
  }
  std::uint64_t expected(core::InterpVariant v) const {
    return checksum(core::correct_image(picture, correction(), v, lut).image);
  }
};

// Runs two frames; both must be the core's picture with no underrun.
void expect_two_frames_of_the_core_on_time(Bench& tb, core::InterpVariant v) {
  tb.scan.body = [&](Initiator& i) {
    for (int f = 0; f < 2; ++f) tb.frame(i, f);
  };
  sc_core::sc_start();
  ASSERT_EQ(tb.dac.frames().size(), 2u);
  const std::uint64_t want = tb.expected(v);
  for (const auto& f : tb.dac.frames()) {
    EXPECT_EQ(f.underruns, 0u) << "frame " << f.frame;
    EXPECT_EQ(f.checksum, want);
  }
}

TEST(InterpolationUnit, OneRowCacheMatchesTheCoreWithOneFrameStoreReadPerPixel) {
  Bench tb(core::InterpVariant::cache1);
  tb.scan.body = [&](Initiator& i) {
    for (int f = 0; f < 2; ++f) tb.frame(i, f);
  };
  sc_core::sc_start();
  const std::uint64_t want = tb.expected(core::InterpVariant::cache1);
  ASSERT_EQ(tb.dac.frames().size(), 2u);
  for (const auto& f : tb.dac.frames()) {
    EXPECT_EQ(f.checksum, want) << "frame " << f.frame;
    EXPECT_EQ(f.underruns, 0u);
  }
  const core::InterpCounters n = tb.interp.counters();
  EXPECT_EQ(n.output_pixels, 2 * kPixels);
  EXPECT_EQ(n.framestore_reads, n.output_pixels) << "exactly one frame-store read per output pixel";
  EXPECT_EQ(n.blanking_reads, 2u * 4 * kH) << "the line-start 2x2 in horizontal blanking";
  // Every read is booked on the read bank's port, and on nothing else.
  const std::uint64_t reads = n.framestore_reads + n.blanking_reads + n.priming_reads;
  EXPECT_EQ(tb.store.bank_stats(kBank).busy_cycles, reads);
  EXPECT_EQ(tb.interp.busy_cycles(), reads);
  EXPECT_EQ(tb.store.bank_stats(1 - kBank).busy_cycles, 0u);
  EXPECT_EQ(tb.interp.wait_cycles(), 0u);
  EXPECT_DOUBLE_EQ(tb.interp.required_clock_mhz(), 25.175) << "lock-step: the pixel clock";
  // The row cache's block RAM: reads on port A, write-backs on port B, as counted.
  ASSERT_EQ(tb.interp.cache_rams().size(), 1u);
  const BlockRam& ram = *tb.interp.cache_rams()[0];
  EXPECT_EQ(ram.reads(BlockRam::kPortA), n.cache_reads);
  EXPECT_EQ(ram.writes(BlockRam::kPortB), n.cache_writes);
  EXPECT_GT(n.cache_writes, 0u);
  EXPECT_EQ(tb.interp.bram_blocks(), ram.blocks());
}

TEST(InterpolationUnit, TwoRowCacheMatchesTheCore) {
  Bench tb(core::InterpVariant::cache2);
  tb.scan.body = [&](Initiator& i) { tb.frame(i, 0); };
  sc_core::sc_start();
  ASSERT_EQ(tb.dac.frames().size(), 1u);
  EXPECT_EQ(tb.dac.frames()[0].checksum, tb.expected(core::InterpVariant::cache2));
  EXPECT_EQ(tb.dac.underruns(), 0u);
  EXPECT_EQ(tb.interp.cache_rams().size(), 2u) << "even and odd rows";
  // The look-ahead fetch unit reads only what neither the neighbourhood nor the two rows
  // hold: fewer reads than pixels, never an estimate, never a stall.
  const auto n = tb.interp.counters();
  EXPECT_LT(n.framestore_reads, kPixels);
  EXPECT_EQ(n.three_point_pixels, 0u);
  EXPECT_EQ(n.lookahead_stalls, 0u);
}

TEST(InterpolationUnit, FourReadsPerPixelUnderrunAtThePixelClock) {
  Bench tb(core::InterpVariant::four, 25.175);
  tb.scan.body = [&](Initiator& i) {
    for (int f = 0; f < 2; ++f) tb.frame(i, f);
  };
  sc_core::sc_start();
  ASSERT_EQ(tb.dac.frames().size(), 2u);
  // Lock-step: pixel 0 of each line on time, every later one needs 4 clocks of its 1.
  for (const auto& f : tb.dac.frames()) EXPECT_EQ(f.underruns, std::uint64_t(kW - 1) * kH) << "frame " << f.frame;
  const core::InterpCounters n = tb.interp.counters();
  EXPECT_EQ(n.framestore_reads, 4 * n.output_pixels);
  EXPECT_TRUE(tb.interp.cache_rams().empty());
  EXPECT_DOUBLE_EQ(tb.interp.required_clock_mhz(), 4 * 25.175) << "four clocks a pixel at the pixel rate";
}

TEST(InterpolationUnit, FourReadsPerPixelKeepUpAtFourClocksAPixel) {
  Bench tb(core::InterpVariant::four, 4 * 25.175);
  expect_two_frames_of_the_core_on_time(tb, core::InterpVariant::four);
  EXPECT_DOUBLE_EQ(tb.interp.required_clock_mhz(), 4 * 25.175);
}

TEST(InterpolationUnit, FourReadsThroughAFifoKeepUpAboveTheirRequiredClock) {
  // Decoupled by 256 pixels of FIFO, four reads a pixel need about their average rate,
  // 4 x 640/800 x 25.175 = 80.6 MHz (the FIFO filled in vertical blanking gives a little back),
  // far below the 100.7 MHz of lock-step.
  Bench tb(core::InterpVariant::four, 90.0, 256);
  expect_two_frames_of_the_core_on_time(tb, core::InterpVariant::four);
  const double need = tb.interp.required_clock_mhz();
  EXPECT_GT(need, 80.0);
  EXPECT_LT(need, 90.0);
  EXPECT_EQ(tb.fifo->max_fill(), 256) << "the unit runs ahead until the FIFO is full";
}

TEST(InterpolationUnit, FourReadsThroughAFifoUnderrunBelowTheirRequiredClock) {
  Bench tb(core::InterpVariant::four, 80.0, 256);
  tb.scan.body = [&](Initiator& i) { tb.frame(i, 0); };
  sc_core::sc_start();
  EXPECT_GT(tb.dac.underruns(), 0u);
  EXPECT_GT(tb.interp.required_clock_mhz(), 80.0);
}

TEST(InterpolationUnit, LineScheduleInCoreClocks) {
  Bench tb(core::InterpVariant::cache1);
  ScanlineExt prime, row0, row1;
  core::InterpCounters after_prime, after_row0;
  tb.scan.body = [&](Initiator& i) {
    prime = tb.line(i, 0, -1);
    after_prime = tb.interp.counters();
    row0 = tb.line(i, 0, 0);
    after_row0 = tb.interp.counters();
    row1 = tb.line(i, 0, 1);
  };
  sc_core::sc_start();
  const sc_time t = tb.tclk();
  EXPECT_EQ(after_prime.output_pixels, 0u) << "priming shows nothing";
  EXPECT_GT(after_prime.priming_reads, 0u);
  // Row 0: loads its 2x2 (4 clocks), then one read a pixel; pixel 0 after the loads, its read
  // and the 4 interpolation stages.  In lock-step the line starts so that pixel 0 comes out in
  // its own display clock, one pixel a clock after it: exactly on time, nothing early.
  EXPECT_EQ(after_row0.blanking_reads - after_prime.blanking_reads, 4u);
  EXPECT_EQ(after_row0.framestore_reads - after_prime.framestore_reads, std::uint64_t(kW));
  EXPECT_TRUE(near(row0.first_ready, tb.vga.pixel_time(0, 0, 0)));
  EXPECT_DOUBLE_EQ(row0.pixel_interval_ps, 1e6 / tb.core_clock.mhz);
  EXPECT_EQ(row0.ready_ps, nullptr);
  EXPECT_TRUE(near(row1.first_ready, tb.vga.pixel_time(0, 1, 0)));
  // That start is in the horizontal blanking: 4 + 1 + 4 clocks, and the pipeline's 5, before it.
  EXPECT_GT(row0.first_ready - t * double(kStages + 4 + 1 + 4), tb.vga.line_start(0, 0));
  EXPECT_EQ(tb.dac.underruns(), 0u);
  // What reached the DAC is the core's row 0 and row 1.
  const cv::Mat want = core::correct_image(tb.picture, correction(), core::InterpVariant::cache1, tb.lut).image;
  EXPECT_EQ(cv::norm(tb.dac.last_image().rowRange(0, 2), want.rowRange(0, 2), cv::NORM_INF), 0.0);
  EXPECT_EQ(row0.source_frame, -1) << "the bank was loaded, not decoded";
}

TEST(InterpolationUnit, BusyBankPortStretchesTheLine) {
  Bench tb(core::InterpVariant::cache1);
  ScanlineExt row4, row5;
  tb.scan.body = [&](Initiator& i) {
    tb.line(i, 0, -1);
    for (int y = 0; y < 4; ++y) tb.line(i, 0, y);
    row4 = tb.line(i, 0, 4);
    row5 = tb.line(i, 0, 5);
  };
  tb.decoder.body = [&](Initiator& i) {
    tb.load(i);
    // One clock before row 5's h-blank, a 640-pixel burst on the read bank's port.
    sc_core::wait(tb.vga.line_start(0, 5) - tb.tclk());
    std::vector<unsigned char> row(tb.picture.ptr(100), tb.picture.ptr(100) + kW * 3);
    sc_time d;
    EXPECT_EQ(i.transport(tlm::TLM_WRITE_COMMAND, kBank * FrameStore::kBankStride + 100u * kW * 3, row.data(),
                          unsigned(row.size()), d),
              tlm::TLM_OK_RESPONSE);
  };
  sc_core::sc_start();
  // Row 5 wanted the port 9 clocks before its first active pixel (151 clocks into its
  // h-blank) and got it when the burst ended, 639 clocks in: 488 clocks late, every pixel.
  EXPECT_EQ(tb.interp.wait_cycles(), 488u);
  EXPECT_EQ(tb.store.bank_stats(kBank).conflicts, 1u);
  EXPECT_EQ(tb.store.bank_stats(kBank).conflict_cycles, 488u);
  EXPECT_TRUE(near(row4.first_ready, tb.vga.pixel_time(0, 4, 0)));
  EXPECT_TRUE(near(row5.first_ready, tb.vga.pixel_time(0, 5, 0) + tb.core_clock.cycles(488)));
  EXPECT_EQ(tb.dac.underruns(), std::uint64_t(kW)) << "row 5, all of it";
}

TEST(InterpolationUnit, DisabledLineIsBlackAndOnTime) {
  Bench tb(core::InterpVariant::cache1);
  ScanlineExt off;
  tb.scan.body = [&](Initiator& i) { off = tb.line(i, 0, 3, /*bank=*/-1); };
  sc_core::sc_start();
  EXPECT_EQ(off.first_ready, tb.vga.pixel_time(0, 3, 0));
  EXPECT_DOUBLE_EQ(off.pixel_interval_ps, 1e6 / 25.175);
  EXPECT_EQ(off.source_frame, -1);
  EXPECT_EQ(cv::countNonZero(tb.dac.last_image().row(3).reshape(1)), 0);
  EXPECT_EQ(tb.dac.underruns(), 0u);
  EXPECT_EQ(tb.interp.counters().output_pixels, 0u);
  EXPECT_EQ(tb.store.bank_stats(kBank).busy_cycles, 0u);
}

TEST(InterpolationUnit, LinesCarryTheInputFrameOfTheRowsTheyRead) {
  Bench tb(core::InterpVariant::cache1);
  ScanlineExt top, middle, bottom;
  tb.decoder.body = [&](Initiator& i) {
    // Input frame 3 wrote the upper half of the read bank, frame 4 the lower half.
    sc_time d;
    for (int r = 0; r < kH; ++r) {
      if (r == 0) tb.store.begin_input_frame(3);
      if (r == kH / 2) tb.store.begin_input_frame(4);
      EXPECT_EQ(i.transport(tlm::TLM_WRITE_COMMAND, kBank * FrameStore::kBankStride + std::uint64_t(r) * kW * 3,
                            tb.picture.ptr(r), kW * 3, d),
                tlm::TLM_OK_RESPONSE);
    }
    sc_core::wait(d);  // the bursts end well before frame 1
  };
  tb.scan.body = [&](Initiator& i) {
    tb.line(i, 1, -1);
    top = tb.line(i, 1, 0);
    middle = tb.line(i, 1, kH / 2);
    bottom = tb.line(i, 1, kH - 1);
  };
  sc_core::sc_start();
  EXPECT_EQ(top.source_frame, 3);
  EXPECT_FALSE(top.mixed_source);
  EXPECT_TRUE(middle.mixed_source) << "the centre row reads input rows 239 and 240";
  EXPECT_EQ(bottom.source_frame, 4);
  EXPECT_FALSE(bottom.mixed_source);
  EXPECT_EQ(tb.store.bank_stats(kBank).conflicts, 0u);
}

}  // namespace
}  // namespace lensvp::models
