// Every target of both boards against the base protocol: hand-built payloads sent through a
// TlmChecker (which must report nothing) test the answers each rule calls for — address,
// command, byte-enable and burst errors, ignore commands that do nothing, delays that never
// shrink, DMI ranges that contain the address, debug transport that neither reads on an
// ignore nor changes the initiator's payload.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>
#include <tlm_utils/tlm_quantumkeeper.h>

#include "block_ram/block_ram.h"
#include "common/hd720_timing.h"
#include "common/tie_off.h"
#include "control_regs/control_regs.h"
#include "frame_store/frame_store.h"
#include "frame_store/row_writer.h"
#include "hd_sink/hd_sink.h"
#include "interp_cache/interp_unit.h"
#include "line_buffer/line_buffer.h"
#include "lensvp_regs.h"
#include "output_fifo/output_fifo.h"
#include "router/router.h"
#include "rv32_cpu/clint.h"
#include "rv32_cpu/code_ram.h"
#include "support/test_initiator.h"
#include "tlm_check/tlm_checker.h"
#include "vga_dac/vga_dac.h"

namespace lensvp::models {
namespace {

using sc_core::sc_time;
using Initiator = test::TestInitiator;
const Clock kClk{"core", 25.175};

// An initiator whose every access passes a checker on its way to the target.
struct Checked {
  Initiator init;
  TlmChecker check;
  explicit Checked(const char* name) : init(name), check((std::string(name) + "_check").c_str()) {
    sc_core::sc_report_handler::set_actions(TlmChecker::kMsgId, sc_core::SC_ERROR, sc_core::SC_DISPLAY);
    sc_core::sc_report_handler::set_actions(sc_core::SC_WARNING, sc_core::SC_DO_NOTHING);
    init.socket.bind(check.in);
  }
  template <class Socket>
  void to(Socket& target) {
    check.out.bind(target);
  }
};

// Every test ends with: the checkers saw no violation.
class Protocol : public ::testing::Test {
 protected:
  void TearDown() override { EXPECT_EQ(TlmChecker::total_violations(), 0u) << "protocol reports"; }
};
using FrameStoreProtocol = Protocol;
using LineBufferProtocol = Protocol;
using DisplayProtocol = Protocol;
using InterpInputProtocol = Protocol;
using RouterProtocol = Protocol;
using RegisterProtocol = Protocol;

constexpr int kW = 8, kH = 4, kC = 3;

struct StoreBench {
  FrameStore store{"store", kW, kH, kC, kClk, SwapPolicy::immediate};
  Checked decoder{"decoder"}, display{"display"};
  StoreBench() {
    decoder.to(store.write_port);
    display.to(store.read_port);
  }
};

TEST_F(FrameStoreProtocol, AnAddressPastTheBanksIsAnAddressErrorNeverBankZero) {
  StoreBench b;
  std::vector<unsigned char> px(kC, 9);
  b.decoder.init.body = [&](Initiator& i) {
    sc_time d;
    EXPECT_EQ(i.transport(tlm::TLM_WRITE_COMMAND, std::uint64_t(1) << 52, px.data(), kC, d),
              tlm::TLM_ADDRESS_ERROR_RESPONSE);  // was bank 0, OK
    EXPECT_EQ(i.transport(tlm::TLM_WRITE_COMMAND, std::uint64_t(1) << 51, px.data(), kC, d),
              tlm::TLM_ADDRESS_ERROR_RESPONSE);  // was a negative bank index
    EXPECT_EQ(i.debug(tlm::TLM_WRITE_COMMAND, std::uint64_t(1) << 52, px.data(), kC), 0u);
  };
  sc_core::sc_start();
  for (int i = 0; i < kW * kH * kC; ++i) ASSERT_EQ(b.store.bank_data(0)[i], 0);
  EXPECT_EQ(b.store.bank_stats(0).busy_cycles, 0u);
}

TEST_F(FrameStoreProtocol, AStreamingBurstIsABurstErrorAndByteEnablesAByteEnableError) {
  StoreBench b;
  std::vector<unsigned char> row(kW * kC, 7);
  const unsigned char be[3] = {0xFF, 0xFF, 0xFF};
  b.decoder.init.body = [&](Initiator& i) {
    sc_time d;
    EXPECT_EQ(i.transport(tlm::TLM_WRITE_COMMAND, 0, row.data(), unsigned(row.size()), d, nullptr, 0, kC),
              tlm::TLM_BURST_ERROR_RESPONSE);
    EXPECT_EQ(i.transport(tlm::TLM_WRITE_COMMAND, 0, row.data(), kC, d, be, 3), tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
  };
  sc_core::sc_start();
  EXPECT_EQ(b.store.bank_stats(0).pixels_written, 0u);
}

TEST_F(FrameStoreProtocol, IgnoreIsNoAccessOnTheBusOrTheDebugPort) {
  StoreBench b;
  std::vector<unsigned char> marker(kW * kC, 0xAB);
  b.display.init.body = [&](Initiator& i) {
    sc_time d;
    EXPECT_EQ(i.transport(tlm::TLM_IGNORE_COMMAND, 0, marker.data(), unsigned(marker.size()), d), tlm::TLM_OK_RESPONSE);
    EXPECT_EQ(d, sc_core::SC_ZERO_TIME);
    EXPECT_EQ(i.debug(tlm::TLM_IGNORE_COMMAND, 0, marker.data(), unsigned(marker.size())), 0u);  // was a read
  };
  sc_core::sc_start();
  for (unsigned char c : marker) ASSERT_EQ(c, 0xAB);
  EXPECT_EQ(b.store.bank_stats(0).busy_cycles, 0u);
}

TEST_F(FrameStoreProtocol, ARefusedDmiRangeNeverCoversABank) {
  StoreBench b;
  tlm::tlm_dmi past, gap, bank1;
  bool g_past = true, g_gap = true, g_bank1 = false;
  b.display.init.body = [&](Initiator& i) {
    g_past = i.dmi(2 * FrameStore::kBankStride + 5, past);
    g_gap = i.dmi(kW * kH * kC + 1, gap);  // bank 0, after its frame
    g_bank1 = i.dmi(FrameStore::kBankStride + 6, bank1);
  };
  sc_core::sc_start();
  EXPECT_FALSE(g_past);
  EXPECT_EQ(past.get_start_address(), 2 * FrameStore::kBankStride);
  EXPECT_EQ(past.get_end_address(), ~std::uint64_t(0));
  EXPECT_FALSE(g_gap);
  EXPECT_EQ(gap.get_start_address(), std::uint64_t(kW * kH * kC));
  EXPECT_EQ(gap.get_end_address(), FrameStore::kBankStride - 1);
  ASSERT_TRUE(g_bank1);
  EXPECT_EQ(bank1.get_start_address(), FrameStore::kBankStride);
}

TEST_F(FrameStoreProtocol, DelaysComeBackNoSmallerAndARowWriterNeverSendsANegativeOne) {
  StoreBench b;
  std::vector<unsigned char> row(kW * kC, 3);
  sc_time d_ahead, end;
  b.decoder.init.body = [&](Initiator& i) {
    d_ahead = kClk.cycles(50);
    EXPECT_EQ(i.transport(tlm::TLM_WRITE_COMMAND, 0, row.data(), unsigned(row.size()), d_ahead), tlm::TLM_OK_RESPONSE);
    // A row whose arrival is already past (the writer was held by its previous burst).
    sc_core::wait(kClk.cycles(200));
    tlm_utils::tlm_quantumkeeper qk;
    qk.reset();
    end = write_row(i.socket, qk, kW * kC, row.data(), unsigned(row.size()), kClk.cycles(100), "test");
  };
  sc_core::sc_start();
  EXPECT_EQ(d_ahead, kClk.cycles(50 + kW));
  EXPECT_EQ(end, kClk.cycles(200 + kW)) << "written from now, not from its past arrival";
}

// ---- line buffer -----------------------------------------------------------------------------

struct LineBench {
  LineBufferGeometry g;
  std::unique_ptr<LineBuffer> buffer;
  Checked filler{"filler"}, reader{"reader"};
  LineBench() {
    g.width = 16;
    g.lines = 7;
    g.taps = 7;
    g.channels = 3;
    g.frame_rows = 20;
    buffer = std::make_unique<LineBuffer>("buffer", g, virtex2_xc2v1000(), kClk);
    filler.to(buffer->fill);
    reader.to(buffer->read);
  }
};

TEST_F(LineBufferProtocol, ARowPastTheFrameIsAnAddressErrorNotAnAlias) {
  LineBench b;
  const std::uint64_t rb = b.buffer->row_bytes();
  std::vector<unsigned char> row(rb, 1);
  b.filler.init.body = [&](Initiator& i) {
    sc_time d;
    EXPECT_EQ(i.transport(tlm::TLM_WRITE_COMMAND, rb * ((std::uint64_t(1) << 32) + 1), row.data(), unsigned(rb), d),
              tlm::TLM_ADDRESS_ERROR_RESPONSE);  // was row 1
    EXPECT_EQ(i.transport(tlm::TLM_WRITE_COMMAND, rb * (std::uint64_t(1) << 31), row.data(), unsigned(rb), d),
              tlm::TLM_ADDRESS_ERROR_RESPONSE);  // was before the buffer
    EXPECT_EQ(i.transport(tlm::TLM_WRITE_COMMAND, rb * 20, row.data(), unsigned(rb), d),
              tlm::TLM_ADDRESS_ERROR_RESPONSE);
    EXPECT_EQ(i.transport(tlm::TLM_WRITE_COMMAND, rb * 19, row.data(), unsigned(rb), d), tlm::TLM_OK_RESPONSE);
  };
  sc_core::sc_start();
  EXPECT_FALSE(b.buffer->holds(1));
  EXPECT_TRUE(b.buffer->holds(19));
  EXPECT_EQ(b.buffer->rows_filled(), 1u);
}

TEST_F(LineBufferProtocol, AReadIsACommandErrorAndByteEnablesAByteEnableError) {
  LineBench b;
  const std::uint64_t rb = b.buffer->row_bytes();
  std::vector<unsigned char> row(rb, 1), be(rb, 0xFF);
  b.filler.init.body = [&](Initiator& i) {
    sc_time d;
    EXPECT_EQ(i.transport(tlm::TLM_READ_COMMAND, 0, row.data(), unsigned(rb), d), tlm::TLM_COMMAND_ERROR_RESPONSE);
    EXPECT_EQ(i.transport(tlm::TLM_WRITE_COMMAND, 0, row.data(), unsigned(rb), d, be.data(), unsigned(rb)),
              tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
    EXPECT_EQ(i.transport(tlm::TLM_WRITE_COMMAND, 0, row.data(), unsigned(rb), d, nullptr, 0, 6),
              tlm::TLM_BURST_ERROR_RESPONSE);
  };
  sc_core::sc_start();
  EXPECT_EQ(b.buffer->rows_filled(), 0u);
}

TEST_F(LineBufferProtocol, DmiIsGrantedOnlyForAddressesInsideTheStorage) {
  LineBench b;
  const std::uint64_t bytes = std::uint64_t(b.g.capacity()) * b.g.channels * b.g.width * 2;
  tlm::tlm_dmi in, out;
  bool g_in = false, g_out = true;
  b.reader.init.body = [&](Initiator& i) {
    g_in = i.dmi(bytes - 2, in);
    g_out = i.dmi(bytes + 100, out);
  };
  sc_core::sc_start();
  ASSERT_TRUE(g_in);
  EXPECT_EQ(in.get_end_address(), bytes - 1);
  EXPECT_FALSE(g_out);
  EXPECT_EQ(out.get_start_address(), bytes);
}

// ---- displays (VGA DAC, 720p sink) and scanline inputs -----------------------------------------

// Sends row 0 of frame 0 with `edit` applied; returns the status.
template <class Edit>
tlm::tlm_response_status scanline(Initiator& i, std::vector<unsigned char>& pixels, Edit edit) {
  ScanlineExt ext;
  ext.first_ready = sc_core::SC_ZERO_TIME;
  ext.pixel_interval_ps = 1;
  tlm::tlm_generic_payload gp;
  gp.set_command(tlm::TLM_WRITE_COMMAND);
  gp.set_address(0);
  gp.set_data_ptr(pixels.data());
  gp.set_data_length(unsigned(pixels.size()));
  gp.set_streaming_width(unsigned(pixels.size()));
  gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  gp.set_extension(&ext);
  edit(gp);
  sc_time d;
  i.socket->b_transport(gp, d);
  gp.clear_extension(&ext);
  return gp.get_response_status();
}

template <class Display>
void display_keeps_the_rules(Display& display, Checked& source, int width) {
  std::vector<unsigned char> pixels(std::size_t(width) * 3, 200), zero_be(pixels.size(), 0);
  source.to(display.in);
  source.init.body = [&](Initiator& i) {
    EXPECT_EQ(scanline(i, pixels, [](tlm::tlm_generic_payload& gp) { gp.set_command(tlm::TLM_READ_COMMAND); }),
              tlm::TLM_COMMAND_ERROR_RESPONSE);  // was a generic error
    EXPECT_EQ(scanline(i, pixels,
                       [&](tlm::tlm_generic_payload& gp) {
                         gp.set_byte_enable_ptr(zero_be.data());
                         gp.set_byte_enable_length(unsigned(zero_be.size()));
                       }),
              tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);  // was displayed
    EXPECT_EQ(scanline(i, pixels, [](tlm::tlm_generic_payload& gp) { gp.set_streaming_width(3); }),
              tlm::TLM_BURST_ERROR_RESPONSE);
    EXPECT_EQ(scanline(i, pixels, [](tlm::tlm_generic_payload& gp) { gp.set_command(tlm::TLM_IGNORE_COMMAND); }),
              tlm::TLM_OK_RESPONSE);
    display.end_frame(0);
  };
  sc_core::sc_start();
  ASSERT_EQ(display.frames().size(), 1u);
  // Nothing was shown: no sample of the line's value anywhere in the frame.
  EXPECT_EQ(cv::countNonZero(display.last_image().reshape(1) == 200), 0);
}

TEST_F(DisplayProtocol, TheVgaDacShowsOnlyWholeLineWrites) {
  VgaDac dac("dac", VgaTiming{}, 3);
  Checked source("source");
  display_keeps_the_rules(dac, source, dac.timing().h_active);
}

TEST_F(DisplayProtocol, The720pSinkShowsOnlyWholeLineWrites) {
  HdSink sink("sink", hd720_timing(50));
  Checked source("source");
  display_keeps_the_rules(sink, source, sink.timing().h_active);
}

// The interpolator's coordinate input and the output FIFO's input: a read, byte enables or a
// streaming width send nothing on to the display.
struct InterpBench {
  VgaTiming vga;
  FrameStore store{"store", 640, 480, 3, kClk, SwapPolicy::immediate};
  VgaDac dac{"dac", vga, 3};
  InterpolationUnit interp{"interp", kClk, vga, store, core::InterpVariant::four, spartan2_xc2s200()};
  Checked scan{"scan"};
  TlmChecker to_dac{"to_dac"};
  Initiator decoder{"decoder"};  // (unused)
  InterpBench() {
    scan.to(interp.coords_in);
    interp.frame_read.bind(store.read_port);
    interp.pixels_out.bind(to_dac.in);
    to_dac.out.bind(dac.in);
    decoder.socket.bind(store.write_port);
  }
};

TEST_F(InterpInputProtocol, AReadOfTheCoordinateInputIsACommandErrorAndSendsNoLine) {
  InterpBench b;
  std::vector<core::Coord> coords(640);
  for (int x = 0; x < 640; ++x) coords[std::size_t(x)] = {x << kCoordFracBits, 5 << kCoordFracBits};
  b.scan.init.body = [&](Initiator& i) {
    auto send = [&](tlm::tlm_command cmd, int row) {
      ScanlineExt ext;
      ext.row = row;
      ext.bank = 1;
      tlm::tlm_generic_payload gp;
      gp.set_command(cmd);
      gp.set_address(std::uint64_t(row < 0 ? 0 : row));
      gp.set_data_ptr(reinterpret_cast<unsigned char*>(coords.data()));
      gp.set_data_length(unsigned(coords.size() * sizeof(core::Coord)));
      gp.set_streaming_width(gp.get_data_length());
      gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
      gp.set_extension(&ext);
      sc_time d;
      i.socket->b_transport(gp, d);
      gp.clear_extension(&ext);
      return gp.get_response_status();
    };
    EXPECT_EQ(send(tlm::TLM_WRITE_COMMAND, -1), tlm::TLM_OK_RESPONSE);  // priming
    EXPECT_EQ(send(tlm::TLM_READ_COMMAND, 0), tlm::TLM_COMMAND_ERROR_RESPONSE);  // was OK, and the line went out
    EXPECT_EQ(send(tlm::TLM_IGNORE_COMMAND, 1), tlm::TLM_OK_RESPONSE);
    b.dac.end_frame(0);
  };
  sc_core::sc_start();
  // Row 0 is shown as a row that never came, like row 479 (never sent).
  EXPECT_EQ(b.dac.last_image().at<cv::Vec3b>(0, 10), b.dac.last_image().at<cv::Vec3b>(479, 10)) << "no line reached the DAC";
}

TEST_F(InterpInputProtocol, TheOutputFifoTakesOnlyWholeLineWrites) {
  VgaTiming vga;
  VgaDac dac("dac", vga, 3);
  OutputFifo fifo("fifo", 64, 3, kClk, display_raster(vga), vga.frame_period(), spartan2_xc2s200());
  Checked unit("unit");
  TlmChecker out("out");
  unit.to(fifo.in);
  fifo.out.bind(out.in);
  out.out.bind(dac.in);
  std::vector<unsigned char> pixels(640 * 3, 50);
  unit.init.body = [&](Initiator& i) {
    EXPECT_EQ(scanline(i, pixels, [](tlm::tlm_generic_payload& gp) { gp.set_command(tlm::TLM_READ_COMMAND); }),
              tlm::TLM_COMMAND_ERROR_RESPONSE);
    EXPECT_EQ(scanline(i, pixels, [](tlm::tlm_generic_payload& gp) { gp.set_streaming_width(3); }),
              tlm::TLM_BURST_ERROR_RESPONSE);
    dac.end_frame(0);
  };
  sc_core::sc_start();
  EXPECT_EQ(cv::countNonZero(dac.last_image().reshape(1) == 50), 0) << "no line reached the DAC";
}

// A frame-store read port stand-in that grants DMI onto one of two whole-bank buffers and can
// move it (invalidating first, as the protocol requires).
struct MovingBank : sc_core::sc_module {
  tlm_utils::simple_target_socket<MovingBank> socket;
  std::vector<std::uint8_t> a, b;
  bool use_b = false;
  std::uint64_t base;
  MovingBank(sc_core::sc_module_name n, std::size_t bytes, std::uint64_t bank_base)
      : sc_module(n), socket("socket"), a(bytes, 10), b(bytes, 90), base(bank_base) {
    socket.register_get_direct_mem_ptr(this, &MovingBank::dmi);
  }
  bool dmi(tlm::tlm_generic_payload&, tlm::tlm_dmi& d) {
    d.set_dmi_ptr(use_b ? b.data() : a.data());
    d.set_start_address(base);
    d.set_end_address(base + a.size() - 1);
    d.allow_read();
    return true;
  }
  void move() {
    use_b = true;
    socket->invalidate_direct_mem_ptr(base, base + a.size() - 1);
  }
};

TEST_F(InterpInputProtocol, TheInterpolatorTakesDmiAgainAfterTheStoreInvalidatesIt) {
  VgaTiming vga;
  FrameStore store("store", 640, 480, 3, kClk, SwapPolicy::immediate);
  VgaDac dac("dac", vga, 3);
  InterpolationUnit interp("interp", kClk, vga, store, core::InterpVariant::cache1, spartan2_xc2s200());
  MovingBank bank("bank", std::size_t(640) * 480 * 3, store.bank_base(1));
  TieOff read_tie("read_tie"), write_tie("write_tie");
  Checked scan("scan");
  TlmChecker to_bank("to_bank");
  scan.to(interp.coords_in);
  interp.frame_read.bind(to_bank.in);
  to_bank.out.bind(bank.socket);
  interp.pixels_out.bind(dac.in);
  read_tie.socket.bind(store.read_port);
  write_tie.socket.bind(store.write_port);
  std::vector<std::unique_ptr<TieOff>> cache_ties;
  for (auto& ram : interp.cache_rams())
    for (auto* port : {&ram->port_a, &ram->port_b}) {
      cache_ties.push_back(std::make_unique<TieOff>(sc_core::sc_gen_unique_name("cache_tie")));
      cache_ties.back()->socket.bind(*port);
    }
  std::vector<core::Coord> coords(640);
  for (int x = 0; x < 640; ++x) coords[std::size_t(x)] = {x << kCoordFracBits, 7 << kCoordFracBits};
  scan.init.body = [&](Initiator& i) {
    auto send = [&](int row) {
      ScanlineExt ext;
      ext.row = row;
      ext.bank = 1;
      ext.start = row < 0 ? vga.line_start(0, 0) - vga.line_period() * 2.0 : vga.line_start(0, row);
      sc_core::wait(ext.start - sc_core::sc_time_stamp());
      tlm::tlm_generic_payload gp;
      gp.set_command(tlm::TLM_WRITE_COMMAND);
      gp.set_address(std::uint64_t(std::max(row, 0)));
      gp.set_data_ptr(reinterpret_cast<unsigned char*>(coords.data()));
      gp.set_data_length(unsigned(coords.size() * sizeof(core::Coord)));
      gp.set_streaming_width(gp.get_data_length());
      gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
      gp.set_extension(&ext);
      sc_time d;
      i.socket->b_transport(gp, d);
      gp.clear_extension(&ext);
      EXPECT_EQ(gp.get_response_status(), tlm::TLM_OK_RESPONSE);
    };
    send(-1);
    send(0);
    bank.move();
    send(1);
    dac.end_frame(0);
  };
  sc_core::sc_start();
  EXPECT_EQ(dac.last_image().at<cv::Vec3b>(0, 100), cv::Vec3b(10, 10, 10));
  EXPECT_EQ(dac.last_image().at<cv::Vec3b>(1, 100), cv::Vec3b(90, 90, 90)) << "read through the withdrawn pointer";
}

// ---- router ----------------------------------------------------------------------------------

// A target that looks at the initiator's own payload while a debug access is in it.
struct DebugProbe : sc_core::sc_module {
  tlm_utils::simple_target_socket<DebugProbe> socket;
  const tlm::tlm_generic_payload* initiators = nullptr;
  unsigned initiators_length_inside = 0;
  explicit DebugProbe(sc_core::sc_module_name n) : sc_module(n), socket("socket") {
    socket.register_transport_dbg(this, &DebugProbe::dbg);
  }
  unsigned dbg(tlm::tlm_generic_payload& gp) {
    initiators_length_inside = initiators->get_data_length();
    return gp.get_data_length();
  }
};

TEST_F(RouterProtocol, AClippedDebugAccessLeavesTheInitiatorsDataLengthAlone) {
  Router bus("bus");
  DebugProbe probe("probe");
  Checked cpu("cpu");
  cpu.to(bus.target);
  bus.initiator.bind(probe.socket);
  bus.map(0, 0x1000, 16, "probe");
  unsigned n = 0;
  cpu.init.body = [&](Initiator& i) {
    unsigned char buf[32] = {};
    tlm::tlm_generic_payload gp;
    gp.set_command(tlm::TLM_READ_COMMAND);
    gp.set_address(0x1008);
    gp.set_data_ptr(buf);
    gp.set_data_length(32);
    probe.initiators = &gp;
    n = i.socket->transport_dbg(gp);
    EXPECT_EQ(gp.get_data_length(), 32u);
  };
  sc_core::sc_start();
  EXPECT_EQ(n, 8u) << "clipped at the region's end";
  EXPECT_EQ(probe.initiators_length_inside, 32u) << "was 8 during the call";
}

// ---- register-style targets: every rule through the checker --------------------------------

// Word accesses (read, write, ignore), byte enables, a debug ignore and a DMI request at `addr`:
// whatever each target answers, the checker has nothing to report.
void word_traffic(Initiator& i, std::uint64_t addr, bool dmi) {
  std::uint32_t v = 0x12345678;
  sc_time d = kClk.cycles(3);
  const sc_time before = d;
  i.access(tlm::TLM_WRITE_COMMAND, addr, v, d);
  EXPECT_GE(d, sc_core::SC_ZERO_TIME);
  d = before;
  std::vector<unsigned char> bytes(4, 0xCD);
  i.transport(tlm::TLM_IGNORE_COMMAND, addr, bytes.data(), 4, d);
  for (unsigned char c : bytes) EXPECT_EQ(c, 0xCD) << "an ignore moved data";
  const unsigned char be[4] = {0xFF, 0, 0xFF, 0};
  i.transport(tlm::TLM_WRITE_COMMAND, addr, bytes.data(), 4, d, be, 4);
  EXPECT_EQ(i.debug(tlm::TLM_IGNORE_COMMAND, addr, bytes.data(), 4), 0u);
  for (unsigned char c : bytes) EXPECT_EQ(c, 0xCD) << "a debug ignore moved data";
  if (dmi) {
    tlm::tlm_dmi r;
    i.dmi(addr, r);
    tlm::tlm_dmi far;
    i.dmi(addr + (std::uint64_t(1) << 40), far);
  }
}

TEST_F(RegisterProtocol, ControlRegistersKeepEveryRule) {
  ControlRegs regs("regs", kClk);
  sc_core::sc_signal<bool> irq("irq");
  regs.irq.bind(irq);
  Checked cpu("cpu");
  cpu.to(regs.bus);
  cpu.init.body = [](Initiator& i) { word_traffic(i, LENSVP_REG_K, true); };
  sc_core::sc_start();
}

TEST_F(RegisterProtocol, BlockRamKeepsEveryRule) {
  BlockRam ram("ram", spartan2_xc2s200(), 256, 16, kClk);
  Checked cpu("cpu"), other("other");
  cpu.to(ram.port_a);
  other.to(ram.port_b);
  cpu.init.body = [](Initiator& i) { word_traffic(i, 8, true); };
  sc_core::sc_start();
}

TEST_F(RegisterProtocol, CodeRamKeepsEveryRule) {
  CodeRam ram("ram", 1024, kClk);
  Checked cpu("cpu");
  cpu.to(ram.port);
  cpu.init.body = [](Initiator& i) { word_traffic(i, 16, true); };
  sc_core::sc_start();
}

TEST_F(RegisterProtocol, ClintKeepsEveryRuleAndAnIgnoreIsNoRead) {
  Clint clint("clint", Clock{"mtime", 1.0}, kClk);
  sc_core::sc_signal<bool> mtip("mtip"), msip("msip");
  clint.mtip.bind(mtip);
  clint.msip.bind(msip);
  Checked cpu("cpu");
  cpu.to(clint.bus);
  cpu.init.body = [](Initiator& i) { word_traffic(i, Clint::kMtimecmp, true); };
  sc_core::sc_start();
}

}  // namespace
}  // namespace lensvp::models
