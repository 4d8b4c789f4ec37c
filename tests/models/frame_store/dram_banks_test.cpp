// The frame store's DRAM kind (frame_store/dram_banks.h): a line's reads against the DRAM's
// timing.  Each expectation is worked out here from the preset's JEDEC fields.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include <systemc>

#include "dram/dram_config.h"
#include "frame_store/dram_banks.h"
#include "frame_store/frame_store.h"
#include "interp_cache/frame_reads.h"

namespace lensvp::models {
namespace {

using sc_core::sc_time;
const Clock kCore{"core", 25.175};  // the RC100's: one read a clock is one every 39.7 ns

FrameDram ddr3(double read_ahead_ns = 0) {
  FrameDram d;
  d.cfg = dram::preset("ddr3-1600-x16");
  d.read_ahead_ns = read_ahead_ns;
  return d;
}
std::int64_t closed_row_read(const dram::DeviceTiming& t) { return t.tRCD + t.CL + t.burst_cycles(); }
// Lateness in whole DRAM cycles.
std::int64_t cycles(const sc_time& late, const dram::DeviceTiming& t) {
  return std::int64_t(late.to_seconds() * 1e12 / t.tCK_ps + 0.5);
}
// `n` reads of consecutive 3-byte pixels, one a core clock.
std::vector<DramBanks::PixelRead> scan(int n, std::uint64_t from = 0) {
  std::vector<DramBanks::PixelRead> r;
  for (int k = 0; k < n; ++k) r.push_back({from + 3 * std::uint64_t(k), std::uint64_t(k)});
  return r;
}

TEST(DramBanks, AReadOfAClosedRowTakesTrcdClBurstAndTheDefaultReadAheadCoversIt) {
  const dram::DeviceTiming t = ddr3().cfg.t;
  DramBanks on_time(ddr3(), kCore, 3);
  EXPECT_EQ(cycles(on_time.read_ahead(), t), closed_row_read(t));
  const sc_time start(1, sc_core::SC_US);  // long before the first refresh (tREFI = 7.8 us)
  EXPECT_EQ(on_time.read_line(scan(1), start), sc_core::SC_ZERO_TIME);
  // Two cycles less read-ahead than ACT -> RD (tRCD) -> data (CL) -> burst (BL/2): two late.
  DramBanks short_by_two(ddr3(t.ns(double(closed_row_read(t) - 2))), kCore, 3);
  EXPECT_EQ(cycles(short_by_two.read_line(scan(1), start), t), 2);
  EXPECT_EQ(short_by_two.late_lines(), 1u);
}

TEST(DramBanks, ARefreshInALineMakesItLateByAboutTrfcUnlessTheReadAheadCoversIt) {
  const dram::DeviceTiming t = ddr3().cfg.t;
  // A line of 640 reads a core clock apart (25.4 us) holds three refreshes (every tREFI).
  const std::int64_t read_interval = std::int64_t(39.72e3 / t.tCK_ps);
  DramBanks lockstep(ddr3(), kCore, 3);
  const std::int64_t late = cycles(lockstep.read_line(scan(640), sc_time(100, sc_core::SC_NS)), t);
  // The read that meets the REF waits out tRFC (after tRP to close the banks); it may arrive up
  // to one read interval after the REF was issued.
  EXPECT_GE(late, t.tRFC - read_interval);
  EXPECT_LE(late, t.tRFC + t.tRP);
  EXPECT_EQ(lockstep.stats().refreshes, 3u);
  // A read pipeline deeper than tRP + tRFC + a closed-row read (with the queue holding the
  // reads that arrive meanwhile) keeps the line on time.
  DramBanks deep(ddr3(t.ns(double(t.tRP + t.tRFC + closed_row_read(t) + 8))), kCore, 3);
  EXPECT_EQ(deep.read_line(scan(640), sc_time(100, sc_core::SC_NS)), sc_core::SC_ZERO_TIME);
}

TEST(DramBanks, WritesArePostedAndServedInTimeOrderWithTheReads) {
  const dram::DeviceTiming t = ddr3().cfg.t;
  DramBanks banks(ddr3(), kCore, 3);
  // A row of 640 pixels written at 1 us: the writer is told its bursts crossed the bus at peak.
  const sc_time at(1, sc_core::SC_US);
  const sc_time done = banks.write(0x100000, 1920, at);
  EXPECT_EQ(cycles(done - at, t), std::int64_t(1920 / t.access_bytes()) * t.burst_cycles());
  // A line read just after it, in another row: the writes go first (120 accesses of BL/2 and
  // the write-to-read turnaround), so the first reads are late.
  const sc_time late = banks.read_line(scan(64), at);
  EXPECT_GT(cycles(late, t), std::int64_t(1920 / t.access_bytes()) * t.burst_cycles() - closed_row_read(t));
  const dram::DramStats& s = banks.stats();
  EXPECT_EQ(s.ports[DramBanks::kWriter].bytes_written, 1920u);
  EXPECT_EQ(s.ports[DramBanks::kReader].bytes_read, 64u * 3);
  // Read long after the write: the write left its row open in bank 0 (row|bank|column: 1 MiB
  // on is another row of the same bank), so the read first closes it: late by exactly tRP.
  // With the closed-page policy the bank is closed by then: a read is on time.  (A line is not:
  // each read of it opens the row again, and tRC is longer than a read interval.)
  DramBanks open_page(ddr3(), kCore, 3);
  open_page.write(0x100000, 1920, at);
  EXPECT_EQ(cycles(open_page.read_line(scan(64), at + sc_time(2, sc_core::SC_US)), t), t.tRP);
  FrameDram closed = ddr3();
  closed.cfg.c.policy = dram::PagePolicy::closed;
  DramBanks closed_page(closed, kCore, 3);
  closed_page.write(0x100000, 1920, at);
  EXPECT_EQ(closed_page.read_line(scan(1), at + sc_time(2, sc_core::SC_US)), sc_core::SC_ZERO_TIME);
  EXPECT_GT(closed_page.read_line(scan(64), at + sc_time(3, sc_core::SC_US)), sc_core::SC_ZERO_TIME);
  EXPECT_GT(t.ns(t.tRC), 1e3 / kCore.mhz);
}

TEST(DramBanks, ALinesReadsArePlacedByTheVariantsRule) {
  // An 8 x 8 frame, a line whose pixel p has the neighbourhood (p, 1) .. (p + 1, 2).
  constexpr int kW = 8;
  std::vector<core::Coord> coords(kW);
  for (int p = 0; p < kW; ++p) coords[std::size_t(p)] = {p << 8 | 0x80, 1 << 8 | 0x40};
  auto at = [](int x, int y) { return (std::uint64_t(y) * kW + std::uint64_t(x)) * 3; };
  // cache1: the four line-start loads of pixel 0's neighbourhood, then each pixel's
  // bottom-right neighbour at its own clock (the last pixel's clamped to the frame).
  core::LineTiming lt;
  lt.lead = 4;
  std::vector<DramBanks::PixelRead> r;
  place_line_reads(coords.data(), kW, 8, 8, 3, 4 + kW, lt, r);
  ASSERT_EQ(r.size(), 4u + kW);
  EXPECT_EQ(r[0].addr, at(0, 1));  // top-left first
  EXPECT_EQ(r[3].addr, at(1, 2));
  for (int p = 0; p < kW; ++p) {
    EXPECT_EQ(r[std::size_t(4 + p)].addr, at(std::min(p + 1, kW - 1), 2)) << "pixel " << p;
    EXPECT_EQ(r[std::size_t(4 + p)].clock, 4u + std::uint64_t(p));
  }
  // four: all four corners, one a clock, the last (top-left) at the pixel's clock.
  lt.lead = 3, lt.step = 4;
  place_line_reads(coords.data(), kW, 8, 8, 3, 4 * kW, lt, r);
  ASSERT_EQ(r.size(), 4u * kW);
  for (std::size_t k = 0; k < r.size(); ++k) EXPECT_EQ(r[k].clock, k) << "read " << k;
  EXPECT_EQ(r[0].addr, at(1, 2));
  EXPECT_EQ(r[3].addr, at(0, 1));
  // Fewer reads than pixels: spread over the line, at the clocks of the pixels they serve.
  lt.lead = 2, lt.step = 1;
  place_line_reads(coords.data(), kW, 8, 8, 3, 4, lt, r);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r[1].addr, at(3, 2));
  EXPECT_EQ(r[1].clock, 4u);
}

TEST(DramBanks, TheBoardsParametersMakeTheDram) {
  params::ParamTree tree;
  FrameStore::declare_memory_params(tree, "frame_store");
  const params::ParamSet sram(tree);
  EXPECT_FALSE(FrameStore::memory_from_params(sram, "frame_store").has_value());
  params::ParamSet ddr(tree);
  ddr.set("frame_store.kind", "ddr", "test");
  ddr.set("frame_store.dram.preset", "ddr4-3200-x64", "test");
  ddr.set("frame_store.dram.policy", "closed", "test");
  const auto d = FrameStore::memory_from_params(ddr, "frame_store");
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->cfg.preset, "ddr4-3200-x64");
  EXPECT_EQ(d->cfg.t.tCK_ps, dram::preset("ddr4-3200-x64").t.tCK_ps);
  EXPECT_EQ(d->cfg.c.policy, dram::PagePolicy::closed);
  EXPECT_THROW(ddr.set("frame_store.dram.preset", "ddr5-9999", "test"), params::ParamError);
}

}  // namespace
}  // namespace lensvp::models
