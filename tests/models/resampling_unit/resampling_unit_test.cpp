// ResamplingUnit: the initiation interval and latency from the datapath's resources, and the
// rate the model delivers at a clock (rows back to back when the unit cannot keep up: one
// output pixel per II clocks), with the pixels the core computes.
#include <gtest/gtest.h>

#include <vector>

#include "common/checksum.h"
#include "hd_source/hd_source.h"
#include "resampler_core/fir_bank.h"
#include "output_fifo/output_fifo.h"
#include "resampling_unit/resampling_unit.h"
#include "tlm_check/tlm_checker.h"

namespace lensvp::models {
namespace {

using sc_core::sc_time;

TEST(UnitDatapath, TwoClocksAPixelFromTheShiftRegisterAndLineBufferPort) {
  UnitDatapath d;
  EXPECT_EQ(d.initiation_interval(), 2) << "up to 2 intermediate samples a pixel, one read port a memory";
  EXPECT_DOUBLE_EQ(d.pixel_rate(), 52.5e6);
  d.clock.mhz = 120;
  EXPECT_DOUBLE_EQ(d.pixel_rate(), 60e6);
  d.read_ports = 2;  // both ports for reading (the fill elsewhere): the multipliers still need 2 clocks
  EXPECT_EQ(d.initiation_interval(), 2);
  d.v_multipliers = 14;
  EXPECT_EQ(d.initiation_interval(), 1);
  d = UnitDatapath{};
  d.h_multipliers = 4;  // 7 taps on 4 multipliers
  EXPECT_EQ(d.initiation_interval(), 2);
  d.v_multipliers = 4;  // 14 products a pixel on 4 multipliers
  EXPECT_EQ(d.initiation_interval(), 4);
  EXPECT_EQ(UnitDatapath{}.fir_stages(), 5);
  EXPECT_EQ(UnitDatapath{}.latency_clocks(), 14);
  d = UnitDatapath{};
  d.max_shift = 0;
  EXPECT_THROW(d.initiation_interval(), std::invalid_argument);
}

// Records every scanline the unit sends (and passes it on to the sink).
struct Tap : sc_core::sc_module {
  tlm_utils::simple_target_socket<Tap> in;
  tlm_utils::simple_initiator_socket<Tap> out;
  std::vector<ScanlineExt> lines;
  explicit Tap(sc_core::sc_module_name n) : sc_module(n), in("in"), out("out") {
    in.register_b_transport(this, &Tap::b_transport);
  }
  void b_transport(tlm::tlm_generic_payload& gp, sc_time& d) {
    ScanlineExt* e = nullptr;
    gp.get_extension(e);
    if (e) lines.push_back(*e);
    out->b_transport(gp, d);
  }
};

// The hd720 datapath's parts around the unit: camera -> frame store -> unit (+ line buffer) and
// the output FIFO (fifo_depth > 0) -> sink.  The unit's line-buffer read port and its scanline
// output are left for the test to bind (directly, or through a tap or checker).
struct Parts {
  Parts(double mhz, int fps, int frames, int fifo_depth = 512)
      : clk{"unit", mhz},
        timing(hd720_timing(fps)),
        core(std::make_shared<const resampler::FineResampler>(resampler::mesh_from_barrel(resampler::default_lens()),
                                                              resampler::make_fir_bank())),
        camera(std::make_shared<FrameSource>("@pattern", cv::Size(1280, 720), 16.0 / 9.0)),
        store("store", 1280, 720, 3, clk, SwapPolicy::immediate, 0x400000),
        source("source", camera, store, timing),
        buffer("buffer", LineBufferGeometry{}, virtex2_xc2v1000(), clk),
        sink("sink", timing),
        unit("unit", [&] {
          UnitDatapath d;
          d.clock = clk;
          return d;
        }(), core, store, buffer, timing, frames, display_path(mhz, 74.25, fifo_depth, "resampling unit")) {
    unit.frame_end.bind(sink.vsync_in);
    source.out.bind(store.write_port);
    source.select.bind(store.input_select);
    unit.frame_read.bind(store.read_port);
    unit.bank_port.bind(store.output_select);
    unit.fill.bind(buffer.fill);
    if (fifo_depth > 0) {
      fifo = std::make_unique<OutputFifo>("fifo", fifo_depth, 3, clk, display_raster(timing), timing.frame_period(),
                                          virtex2_xc2v1000());
      fifo->out.bind(sink.in);
    }
    tlm::tlm_global_quantum::instance().set(timing.line_period());
    sc_core::sc_report_handler::set_actions(sc_core::SC_WARNING, sc_core::SC_DO_NOTHING);
    sc_core::sc_report_handler::set_actions(sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
  }
  // Where the unit's scanlines (or a tap's) go: the FIFO, or the sink in lock-step.
  tlm::tlm_target_socket<>& display_in() {
    if (fifo) return fifo->in;
    return sink.in;
  }
  Clock clk;
  Hd720Timing timing;
  std::shared_ptr<const resampler::FineResampler> core;
  std::shared_ptr<FrameSource> camera;
  FrameStore store;
  HdSource source;
  LineBuffer buffer;
  HdSink sink;
  ResamplingUnit unit;
  std::unique_ptr<OutputFifo> fifo;
};

// unit -> tap -> output FIFO (fifo_depth > 0) -> sink; fifo_depth 0: lock-step, no FIFO.
struct Board : Parts {
  explicit Board(double mhz, int fps, int frames, int fifo_depth = 512) : Parts(mhz, fps, frames, fifo_depth), tap("tap") {
    unit.buffer_read.bind(buffer.read);
    unit.pixels_out.bind(tap.in);
    tap.out.bind(display_in());
  }
  Tap tap;
};

// Output pixels a second the model delivered: rows back to back (the unit lags the 60 Hz
// raster), width pixels from one row's first ready pixel to the next's.
double delivered_rate(const Board& b) {
  const auto& l = b.tap.lines;
  const int a = 100, z = 500;  // well into frame 0: every row waits only for the one before
  return 1280.0 * (z - a) / (l[std::size_t(z)].first_ready - l[std::size_t(a)].first_ready).to_seconds();
}

TEST(ResamplingUnit, DeliversHalfAPixelAClockAt105MHz) {
  Board b(105.0, 60, 2);
  sc_core::sc_start();
  // Lagging the 60 Hz raster, the unit makes the rows it starts before the next vsync (which
  // resets it); the rest of each frame is never sent.
  ASSERT_GT(b.tap.lines.size(), 2u * 600);
  ASSERT_LT(b.tap.lines.size(), 2u * 720);
  EXPECT_EQ(b.tap.lines.back().frame, 1);
  EXPECT_NEAR(delivered_rate(b) / 1e6, 52.5, 1e-3);
  EXPECT_DOUBLE_EQ(b.tap.lines[5].pixel_interval_ps, 2e6 / 105.0);
  EXPECT_GT(b.sink.underruns(), 0u);
  // The frame in the line buffer is the one the frame store held; frame 1 shows input 0.
  EXPECT_EQ(b.sink.frames().at(1).source_frame, 0);
}

TEST(ResamplingUnit, DeliveredRateScalesWithTheClock) {
  Board b(100.0, 60, 1);
  sc_core::sc_start();
  EXPECT_NEAR(delivered_rate(b) / 1e6, 50.0, 1e-3);
}

TEST(ResamplingUnit, ThroughTheFifoRowsRunAheadOfTheDisplayAsFarAsItHolds) {
  Board b(105.0, 50, 2);
  sc_core::sc_start();
  EXPECT_EQ(b.sink.underruns(), 0u);
  EXPECT_EQ(b.fifo->max_fill(), 512);
  EXPECT_GT(b.fifo->backpressure_cycles(), 0u) << "the unit is faster than the display over a frame";
  for (int y : {0, 1, 359, 719}) {
    const auto& e = b.tap.lines[std::size_t(720 + y)];
    const sc_time shown = b.timing.pixel_time(1, y, 0);
    EXPECT_LT(e.first_ready, shown) << y;
  }
  // Port A: taps reads a column and channel; port B: one row per input row a frame.
  EXPECT_EQ(b.buffer.reads(), 2u * 720 * 1280 * 7 * 3);
  EXPECT_EQ(b.buffer.rows_filled(), 2u * 720);
}

TEST(ResamplingUnit, InLockStepEachRowComesOutInItsOwnSampleClocks) {
  // 148.5 MHz = 2 x 74.25: two clocks a sample, the unit's II; no FIFO.
  Board b(148.5, 50, 2, 0);
  sc_core::sc_start();
  EXPECT_EQ(b.sink.underruns(), 0u);
  for (int y : {0, 1, 359, 719}) {
    const auto& e = b.tap.lines[std::size_t(720 + y)];
    EXPECT_NEAR(e.first_ready.to_seconds(), b.timing.pixel_time(1, y, 0).to_seconds(), 2e-12) << y;
    EXPECT_DOUBLE_EQ(e.pixel_interval_ps, 2e6 / 148.5);
  }
  EXPECT_DOUBLE_EQ(b.unit.required_clock_mhz(), 148.5);
}

TEST(ResamplingUnit, InLockStepAtTheSampleClockEveryPixelButTheFirstIsLate) {
  Board b(74.25, 50, 1, 0);
  sc_core::sc_start();
  EXPECT_EQ(b.sink.underruns(), 720u * 1279) << "2 clocks a pixel, 1 clock a sample";
  EXPECT_DOUBLE_EQ(b.unit.required_clock_mhz(), 148.5);
}

TEST(ResamplingUnit, LockStepRefusesAClockThatIsNoMultipleOfTheSampleClock) {
  EXPECT_THROW(display_path(105.0, 74.25, 0, "resampling unit"), std::invalid_argument);
  EXPECT_EQ(display_path(148.5, 74.25, 0, "resampling unit").clocks_per_pixel, 2);
}

// The unit reuses its scanline payload line after line: a target that sets the DMI-allowed hint
// (as the base protocol lets it) must not leave it set on the next line's request — the
// checker in front of it would report it.
struct HintingTap : sc_core::sc_module {
  tlm_utils::simple_target_socket<HintingTap> in;
  tlm_utils::simple_initiator_socket<HintingTap> out;
  int lines = 0;
  explicit HintingTap(sc_core::sc_module_name n) : sc_module(n), in("in"), out("out") {
    in.register_b_transport(this, &HintingTap::b_transport);
  }
  void b_transport(tlm::tlm_generic_payload& gp, sc_time& d) {
    ++lines;
    out->b_transport(gp, d);
    gp.set_dmi_allowed(true);
  }
};

TEST(ResamplingUnit, AReusedScanlinePayloadStartsEveryLineWithTheDmiHintCleared) {
  Parts b(105.0, 50, 1);
  TlmChecker check("check");
  HintingTap tap("tap");
  b.unit.buffer_read.bind(b.buffer.read);
  b.unit.pixels_out.bind(check.in);
  check.out.bind(tap.in);
  tap.out.bind(b.display_in());
  sc_core::sc_report_handler::set_actions(TlmChecker::kMsgId, sc_core::SC_ERROR, sc_core::SC_DISPLAY);
  sc_core::sc_start();
  EXPECT_EQ(tap.lines, 720);
  EXPECT_EQ(check.violations(TlmChecker::Rule::dmi_allowed_on_entry), 0u);
  EXPECT_EQ(check.violations(), 0u);
}

// Between the unit and the line buffer: counts the unit's DMI requests and, at the times it is
// given, invalidates DMI towards the unit as the buffer would (the whole storage, or a range past it).
struct DmiRevoker : sc_core::sc_module {
  tlm_utils::simple_target_socket<DmiRevoker> in;
  tlm_utils::simple_initiator_socket<DmiRevoker> out;
  int requests = 0;
  std::vector<std::pair<sc_time, std::pair<sc_dt::uint64, sc_dt::uint64>>> revoke;
  SC_HAS_PROCESS(DmiRevoker);
  explicit DmiRevoker(sc_core::sc_module_name n) : sc_module(n), in("in"), out("out") {
    in.register_b_transport(this, &DmiRevoker::b_transport);
    in.register_get_direct_mem_ptr(this, &DmiRevoker::get_dmi);
    out.register_invalidate_direct_mem_ptr(this, &DmiRevoker::invalidate);
    SC_THREAD(run);
  }
  void b_transport(tlm::tlm_generic_payload& gp, sc_time& d) { out->b_transport(gp, d); }
  bool get_dmi(tlm::tlm_generic_payload& gp, tlm::tlm_dmi& dmi) {
    ++requests;
    return out->get_direct_mem_ptr(gp, dmi);
  }
  void invalidate(sc_dt::uint64 a, sc_dt::uint64 b) { in->invalidate_direct_mem_ptr(a, b); }
  void run() {
    for (const auto& [t, range] : revoke) {
      sc_core::wait(t - sc_core::sc_time_stamp());
      in->invalidate_direct_mem_ptr(range.first, range.second);
    }
  }
};

// The unit reads the line buffer through a DMI pointer; when the buffer invalidates it the unit
// drops it and asks again before its next read, and an invalidation of addresses past the
// storage leaves its pointer alone.  The frames are the core's either way.
TEST(ResamplingUnit, TakesTheLineBuffersDmiAgainAfterAnInvalidationAndOnlyThen) {
  Parts b(105.0, 50, 3);
  DmiRevoker revoker("revoker");
  const LineBufferGeometry& g = b.buffer.geometry();
  const sc_dt::uint64 storage_end = sc_dt::uint64(g.capacity()) * g.channels * g.width * 2 - 1;
  revoker.revoke = {{b.timing.frame_period() * 1.3, {storage_end + 1, storage_end + 4096}},  // past it: kept
                    {b.timing.frame_period() * 1.5, {0, storage_end}},                       // all of it
                    {b.timing.frame_period() * 2.5, {64, 127}}};                              // a part of it
  b.unit.buffer_read.bind(revoker.in);
  revoker.out.bind(b.buffer.read);
  b.unit.pixels_out.bind(b.display_in());
  sc_core::sc_start();
  EXPECT_EQ(revoker.requests, 3) << "the first read, then once after each invalidation inside the storage";
  ASSERT_EQ(b.sink.frames().size(), 3u);
  int compared = 0;
  for (const auto& f : b.sink.frames()) {
    if (f.source_frame < 0 || f.torn) continue;
    const cv::Mat want = b.core->process(b.camera->frame(f.source_frame));
    EXPECT_EQ(f.checksum, fnv1a64(want.data, want.total() * want.elemSize())) << "output frame " << f.frame;
    ++compared;
  }
  EXPECT_GE(compared, 2);
  EXPECT_EQ(b.sink.underruns(), 0u);
}

}  // namespace
}  // namespace lensvp::models
