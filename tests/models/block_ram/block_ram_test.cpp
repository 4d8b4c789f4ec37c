// BlockRam through its two TLM ports: bursts, timing, errors, DMI, debug, counters.
#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <vector>

#include <systemc>
#include <tlm>

#include "block_ram/block_ram.h"
#include "support/test_initiator.h"

namespace lensvp::models {
namespace {

using sc_core::sc_time;

using Initiator = test::TestInitiator;

const Clock kClk{"pix", 25.0};  // 40 ns

// A 256x16 RAM (the magnification LUT's shape) with an initiator on each port.
struct Bench {
  BlockRam ram{"ram", spartan2_xc2s200(), 256, 16, kClk};
  Initiator a{"a"};
  Initiator b{"b"};
  Bench() {
    a.socket.bind(ram.port_a);
    b.socket.bind(ram.port_b);
  }
};

TEST(BlockRam, BurstWriteThenReadOnTheOtherPort) {
  Bench tb;
  bool done = false;
  tb.a.body = [&](Initiator& i) {
    sc_time d;
    EXPECT_EQ(i.write(16, {1, 2, 3, 0xFFFF}, d), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(d, kClk.cycles(4));
    sc_core::wait(d);
  };
  tb.b.body = [&](Initiator& i) {
    sc_core::wait(kClk.cycles(10));
    std::vector<std::uint32_t> w(4);
    sc_time d;
    EXPECT_EQ(i.read(16, w, d), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(d, kClk.cycles(4));
    EXPECT_EQ(w, (std::vector<std::uint32_t>{1, 2, 3, 0xFFFF}));
    done = true;
  };
  sc_core::sc_start();
  EXPECT_TRUE(done);
  EXPECT_EQ(tb.ram.data()[4], 1u);
  EXPECT_EQ(tb.ram.data()[7], 0xFFFFu);
}

TEST(BlockRam, OneWordIsOneCycleOnEitherPort) {
  Bench tb;
  sc_time da, db;
  tb.a.body = [&](Initiator& i) { EXPECT_EQ(i.write(0, {7}, da), tlm::TLM_OK_RESPONSE); };
  tb.b.body = [&](Initiator& i) {
    std::vector<std::uint32_t> w(1);
    EXPECT_EQ(i.read(1020, w, db), tlm::TLM_OK_RESPONSE);  // the last word
  };
  sc_core::sc_start();
  EXPECT_EQ(da, kClk.period());
  EXPECT_EQ(db, kClk.period());
  EXPECT_EQ(sc_time(40, sc_core::SC_NS), kClk.period());
}

TEST(BlockRam, WriteDataIsMaskedToTheWidth) {
  BlockRam ram9{"ram9", spartan2_xc2s200(), 640, 9, kClk};
  Initiator a{"a"}, b{"b"};
  a.socket.bind(ram9.port_a);
  b.socket.bind(ram9.port_b);
  std::vector<std::uint32_t> w(2);
  a.body = [&](Initiator& i) {
    sc_time d;
    EXPECT_EQ(i.write(0, {0xDEADBEEF, 0x1FF}, d), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(i.read(0, w, d), tlm::TLM_OK_RESPONSE);
  };
  sc_core::sc_start();
  EXPECT_EQ(ram9.mask(), 0x1FFu);
  EXPECT_EQ(w[0], 0xEFu);  // 0xDEADBEEF & 0x1FF
  EXPECT_EQ(w[1], 0x1FFu);
  EXPECT_EQ(ram9.data()[0], 0xEFu);
}

TEST(BlockRam, FullWidthKeepsAllBits) {
  BlockRam ram{"ram32", virtex2_xc2v1000(), 512, 32, kClk};
  Initiator a{"a"}, b{"b"};
  a.socket.bind(ram.port_a);
  b.socket.bind(ram.port_b);
  std::vector<std::uint32_t> w(1);
  a.body = [&](Initiator& i) {
    sc_time d;
    EXPECT_EQ(i.write(8, {0xDEADBEEF}, d), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(i.read(8, w, d), tlm::TLM_OK_RESPONSE);
  };
  sc_core::sc_start();
  EXPECT_EQ(w[0], 0xDEADBEEFu);
  EXPECT_EQ(ram.blocks(), 1);  // 512x36
}

TEST(BlockRam, ErrorResponses) {
  Bench tb;
  tb.a.body = [&](Initiator& i) {
    sc_time d;
    std::vector<std::uint32_t> one(1), two(2);
    // Out of range, and a burst that runs past the end.
    EXPECT_EQ(i.read(1024, one, d), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    EXPECT_EQ(i.write(1020, {1, 2}, d), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    EXPECT_EQ(i.read(~std::uint64_t(0) - 3, one, d), tlm::TLM_ADDRESS_ERROR_RESPONSE);
    // Misaligned address, odd length, zero length, streaming.
    EXPECT_EQ(i.read(2, one, d), tlm::TLM_BURST_ERROR_RESPONSE);
    EXPECT_EQ(i.transact(tlm::TLM_READ_COMMAND, 0, two, d, 6), tlm::TLM_BURST_ERROR_RESPONSE);
    EXPECT_EQ(i.transact(tlm::TLM_READ_COMMAND, 0, two, d, 2), tlm::TLM_BURST_ERROR_RESPONSE);
    EXPECT_EQ(i.transact(tlm::TLM_WRITE_COMMAND, 0, two, d, 8, nullptr, 0, 4), tlm::TLM_BURST_ERROR_RESPONSE);
    std::vector<std::uint32_t> none;
    EXPECT_EQ(i.transact(tlm::TLM_READ_COMMAND, 0, none, d, 0), tlm::TLM_BURST_ERROR_RESPONSE);
    // Byte enables: partial ones are refused, all-enabled ones are a plain access.
    const unsigned char partial[4] = {0xFF, 0xFF, 0x00, 0x00};
    const unsigned char all[4] = {0xFF, 0xFF, 0xFF, 0xFF};
    EXPECT_EQ(i.transact(tlm::TLM_WRITE_COMMAND, 0, one, d, 4, partial, 4), tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
    EXPECT_EQ(d, sc_core::SC_ZERO_TIME);  // errors take no time
    one[0] = 0x1234;
    EXPECT_EQ(i.transact(tlm::TLM_WRITE_COMMAND, 0, one, d, 4, all, 4), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(d, kClk.cycles(1));
  };
  sc_core::sc_start();
  EXPECT_EQ(tb.ram.data()[0], 0x1234u);
  EXPECT_EQ(tb.ram.writes(BlockRam::kPortA), 1u);  // only the good write counts
  EXPECT_EQ(tb.ram.reads(BlockRam::kPortA), 0u);
}

TEST(BlockRam, DmiPointerIsTheStorage) {
  Bench tb;
  bool granted = false;
  tlm::tlm_dmi dmi;
  std::vector<std::uint32_t> w(1);
  tb.b.body = [&](Initiator& i) {
    tlm::tlm_generic_payload t;
    t.set_address(40);
    t.set_command(tlm::TLM_READ_COMMAND);
    granted = i.socket->get_direct_mem_ptr(t, dmi);
    if (!granted) return;
    // Write through DMI (little-endian word 10), read on the bus.
    unsigned char* p = dmi.get_dmi_ptr();
    p[40] = 0x34;
    p[41] = 0x12;
    sc_time d;
    EXPECT_EQ(i.read(40, w, d), tlm::TLM_OK_RESPONSE);
    // And the other way round.
    EXPECT_EQ(i.write(44, {0xBEEF}, d), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(p[44], 0xEF);
    EXPECT_EQ(p[45], 0xBE);
  };
  sc_core::sc_start();
  ASSERT_TRUE(granted);
  EXPECT_EQ(dmi.get_dmi_ptr(), reinterpret_cast<unsigned char*>(tb.ram.data()));
  EXPECT_EQ(dmi.get_start_address(), 0u);
  EXPECT_EQ(dmi.get_end_address(), 1023u);
  EXPECT_TRUE(dmi.is_read_write_allowed());
  EXPECT_EQ(dmi.get_read_latency(), kClk.cycles(1));
  EXPECT_EQ(dmi.get_write_latency(), kClk.cycles(1));
  EXPECT_EQ(w[0], 0x1234u);
  // DMI traffic is not counted by the model: the initiator reports it.
  EXPECT_EQ(tb.ram.reads(BlockRam::kPortB), 1u);
  EXPECT_EQ(tb.ram.writes(BlockRam::kPortB), 1u);
}

TEST(BlockRam, DmiDeniedBeyondTheEnd) {
  Bench tb;
  bool granted = true;
  tlm::tlm_dmi dmi;
  tb.a.body = [&](Initiator& i) {
    tlm::tlm_generic_payload t;
    t.set_address(1024);
    granted = i.socket->get_direct_mem_ptr(t, dmi);
  };
  sc_core::sc_start();
  EXPECT_FALSE(granted);
  EXPECT_EQ(dmi.get_start_address(), 1024u);
}

TEST(BlockRam, DebugTransportIsUntimedAndUncounted) {
  Bench tb;
  unsigned int n_write = 0, n_read = 0, n_clip = 0;
  unsigned char out[4] = {};
  tb.a.body = [&](Initiator& i) {
    unsigned char in[4] = {0x78, 0x56, 0x34, 0x12};
    tlm::tlm_generic_payload t;
    t.set_command(tlm::TLM_WRITE_COMMAND);
    t.set_address(8);
    t.set_data_ptr(in);
    t.set_data_length(4);
    n_write = i.socket->transport_dbg(t);
    t.set_command(tlm::TLM_READ_COMMAND);
    t.set_data_ptr(out);
    n_read = i.socket->transport_dbg(t);
    unsigned char tail[4] = {};
    t.set_data_ptr(tail);
    t.set_address(1022);  // 2 bytes left
    n_clip = i.socket->transport_dbg(t);
  };
  sc_core::sc_start();
  EXPECT_EQ(n_write, 4u);
  EXPECT_EQ(n_read, 4u);
  EXPECT_EQ(n_clip, 2u);
  EXPECT_EQ(tb.ram.data()[2], 0x5678u);  // masked to 16 bits
  EXPECT_EQ(out[0], 0x78);
  EXPECT_EQ(out[2], 0x00);
  EXPECT_EQ(tb.ram.reads(BlockRam::kPortA), 0u);
  EXPECT_EQ(tb.ram.writes(BlockRam::kPortA), 0u);
  EXPECT_EQ(sc_core::sc_time_stamp(), sc_core::SC_ZERO_TIME);
}

TEST(BlockRam, CountersPerPortAndAccount) {
  Bench tb;
  tb.a.body = [&](Initiator& i) {
    sc_time d;
    EXPECT_EQ(i.write(0, {1, 2, 3}, d), tlm::TLM_OK_RESPONSE);
  };
  tb.b.body = [&](Initiator& i) {
    sc_time d;
    std::vector<std::uint32_t> w(5);
    EXPECT_EQ(i.read(0, w, d), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(i.read(0, w, d), tlm::TLM_OK_RESPONSE);
  };
  sc_core::sc_start();
  EXPECT_EQ(tb.ram.writes(BlockRam::kPortA), 3u);
  EXPECT_EQ(tb.ram.reads(BlockRam::kPortA), 0u);
  EXPECT_EQ(tb.ram.reads(BlockRam::kPortB), 10u);
  EXPECT_EQ(tb.ram.writes(BlockRam::kPortB), 0u);
  tb.ram.account(BlockRam::kPortA, 640, 0);
  tb.ram.account(BlockRam::kPortB, 0, 640);
  EXPECT_EQ(tb.ram.reads(BlockRam::kPortA), 640u);
  EXPECT_EQ(tb.ram.writes(BlockRam::kPortB), 640u);
  EXPECT_THROW(tb.ram.account(2, 1, 1), sc_core::sc_report);
}

TEST(BlockRam, FootprintFromTheDevice) {
  BlockRam line{"line", spartan2_xc2s200(), 640, 9, kClk};
  EXPECT_EQ(line.blocks(), 3);
  EXPECT_EQ(line.footprint().aspect.depth, 1024);
  EXPECT_EQ(line.footprint().aspect.width, 4);
  EXPECT_EQ(line.depth(), 640);
  EXPECT_EQ(line.width(), 9);
  EXPECT_EQ(line.size_bytes(), 2560u);
  for (int i = 0; i < line.depth(); ++i) ASSERT_EQ(line.data()[i], 0u) << "word " << i;
}

TEST(BlockRam, WarnsWhenLargerThanTheDevice) {
  const int before = sc_core::sc_report_handler::get_count("lensvp/block_ram");
  BlockRam big{"big", spartan2_xc2s200(), 4096, 16, kClk};  // 16 blocks of 14
  EXPECT_EQ(big.blocks(), 16);
  EXPECT_EQ(sc_core::sc_report_handler::get_count("lensvp/block_ram"), before + 1);
}

TEST(BlockRam, RejectsBadShapes) {
  EXPECT_THROW(BlockRam("w0", spartan2_xc2s200(), 16, 0, kClk), sc_core::sc_report);
  EXPECT_THROW(BlockRam("w33", spartan2_xc2s200(), 16, 33, kClk), sc_core::sc_report);
  EXPECT_THROW(BlockRam("d0", spartan2_xc2s200(), 0, 8, kClk), sc_core::sc_report);
}

}  // namespace
}  // namespace lensvp::models
