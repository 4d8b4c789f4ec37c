// LineBuffer: block-RAM count from the Virtex-II geometry (the paper's 256-wide configuration
// and 720p), the interleaved organisation (any `taps` consecutive rows in different memories),
// fill bursts (one sample a clock on port B), what it holds after wrapping round, DMI.
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "line_buffer/line_buffer.h"
#include "support/test_initiator.h"

namespace lensvp::models {
namespace {

using sc_core::sc_time;

TEST(LineBufferGeometry, BlockRamsOnVirtexII) {
  const BramDevice dev = virtex2_xc2v1000();
  LineBufferGeometry g;  // 31 lines of 1280 x 3 x 16 bits, 7 taps
  EXPECT_EQ(g.slots(), 5);
  EXPECT_EQ(g.capacity(), 35);
  EXPECT_EQ(g.memory_footprint(dev).blocks, 7) << "6400 x 16 bits: 7 blocks of 1K x 18";
  EXPECT_EQ(g.blocks(dev), 147);
  g.channels = 1;
  EXPECT_EQ(g.blocks(dev), 49) << "grey 720p: still more than the device's 40";
  g.width = 256;
  EXPECT_EQ(g.blocks(dev), 14) << "the paper's 256-wide image: 7 memories of 1280 x 16 (2 blocks)";
  g.lines = 15;
  EXPECT_EQ(g.blocks(dev), 7 * 1) << "3 lines a memory: 768 x 16, one block";
}

TEST(LineBufferGeometry, AnyTapsConsecutiveRowsAreInDifferentMemories) {
  const LineBufferGeometry g;
  for (int r0 = 0; r0 < 200; ++r0) {
    std::set<int> memories;
    for (int k = 0; k < g.taps; ++k) memories.insert(g.slot_of(r0 + k) % g.taps);
    EXPECT_EQ(int(memories.size()), g.taps) << "rows " << r0 << "..";
  }
}

struct Bench {
  LineBufferGeometry g = [] {
    LineBufferGeometry x;
    x.width = 16;
    x.lines = 9;
    x.taps = 3;
    x.channels = 2;
    return x;
  }();
  Clock clk{"unit", 100.0};
  LineBuffer buffer{"buffer", g, virtex2_xc2v1000(), clk};
  test::TestInitiator filler{"filler"}, reader{"reader"};
  Bench() {
    filler.socket.bind(buffer.fill);
    reader.socket.bind(buffer.read);
  }
};

TEST(LineBuffer, FillBurstsTakeOneClockASampleAndWrapRound) {
  Bench b;
  b.filler.body = [&](test::TestInitiator& init) {
    std::vector<std::uint16_t> row(std::size_t(b.g.width * b.g.channels));
    const unsigned bytes = unsigned(b.buffer.row_bytes());
    for (int r = 0; r < 12; ++r) {
      for (std::size_t i = 0; i < row.size(); ++i) row[i] = std::uint16_t(r * 1000 + int(i));
      sc_time d;
      b.buffer.set_fill_frame(r / 10);
      EXPECT_EQ(init.transport(tlm::TLM_WRITE_COMMAND, std::uint64_t(r) * bytes,
                               reinterpret_cast<unsigned char*>(row.data()), bytes, d),
                tlm::TLM_OK_RESPONSE);
      EXPECT_EQ(d, b.clk.cycles(16)) << "16 samples a row, channels in parallel";
    }
    sc_time d;
    EXPECT_EQ(init.transport(tlm::TLM_WRITE_COMMAND, 0, reinterpret_cast<unsigned char*>(row.data()), bytes / 2, d),
              tlm::TLM_BURST_ERROR_RESPONSE)
        << "half a row";
  };
  b.reader.body = [&](test::TestInitiator& init) {
    sc_core::wait(1, sc_core::SC_NS);  // after the filler
    tlm::tlm_dmi dmi;
    ASSERT_TRUE(init.dmi(0, dmi));
    EXPECT_TRUE(dmi.is_read_allowed());
    const auto* base = reinterpret_cast<const std::uint16_t*>(dmi.get_dmi_ptr());
    // 9 lines in memories of 3 slots: capacity 9; rows 3..11 are held, 0..2 overwritten.
    for (int r = 0; r < 12; ++r) EXPECT_EQ(b.buffer.holds(r), r >= 3) << r;
    EXPECT_EQ(base[b.g.row_offset(11) + 5], 11 * 1000 + 5);
    EXPECT_EQ(base[b.g.row_offset(4) + 31], 4 * 1000 + 31);
    EXPECT_EQ(b.buffer.row_frame(11), 1);
    EXPECT_EQ(b.buffer.row_frame(4), 0);
    b.buffer.clear();
    EXPECT_FALSE(b.buffer.holds(11));
  };
  sc_core::sc_start();
  EXPECT_EQ(b.buffer.rows_filled(), 12u);
  EXPECT_EQ(b.buffer.writes(), 12u * 32u);
}

TEST(LineBuffer, RefusesSamplesThatAreNot16Bits) {
  LineBufferGeometry g;
  g.sample_bits = 8;
  EXPECT_THROW(LineBuffer("b", g, virtex2_xc2v1000(), Clock{"c", 100.0}), std::invalid_argument);
}

}  // namespace
}  // namespace lensvp::models
