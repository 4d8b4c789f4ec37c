// The firmware (sw/) running on the RC100 platform: whole simulations, each in both modes - the
// rv32 image on the RV32 core (`image`) and the host-compiled firmware on the host CPU model
// (`host`).  Each test builds its own board and so runs in its own process (ctest; directly:
// --gtest_filter=Mode/FirmwareBoot.<Test>/image).
#include <gtest/gtest.h>

#include <elf.h>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <opencv2/core.hpp>
#include <vector>

#include "core/correction.h"
#include "lensvp_fw.h"
#include "lensvp_regs.h"
#include "rc100/rc100.h"

using namespace lensvp;

namespace {

constexpr std::uint32_t kK030 = 19661;  // round(0.3 * 2^16)
constexpr std::uint32_t kStep = 3277;   // round(0.05 * 2^16)

enum class Mode { host, image };
std::string mode_name(const ::testing::TestParamInfo<Mode>& i) { return i.param == Mode::host ? "host" : "image"; }

platform::Rc100Config config(Mode mode, int frames, models::SwapPolicy swap = models::SwapPolicy::vsync) {
  platform::Rc100Config c;
  if (mode == Mode::image) c.firmware_image = LENSVP_FW_ELF;
  c.frames = frames;
  c.swap = swap;
  c.correction.k = 0.3;
  c.firmware = true;
  c.k_step = 0.05;
  return c;
}

// The suites, each run in both modes.
#define LENSVP_FW_SUITE(S)                                                     \
  class S : public ::testing::TestWithParam<Mode> {                           \
   protected:                                                                 \
    void SetUp() override {                                                   \
      if (GetParam() == Mode::image && std::string(LENSVP_FW_ELF).empty())    \
        GTEST_SKIP() << "no rv32 image (riscv64-unknown-elf-gcc missing)";    \
    }                                                                         \
  };                                                                          \
  INSTANTIATE_TEST_SUITE_P(Mode, S, ::testing::Values(Mode::host, Mode::image), mode_name)
LENSVP_FW_SUITE(FirmwareBoot);
LENSVP_FW_SUITE(FirmwareLut);
LENSVP_FW_SUITE(FirmwareKeys);
LENSVP_FW_SUITE(FirmwareBanks);
LENSVP_FW_SUITE(FirmwareFaults);
LENSVP_FW_SUITE(FirmwareTrace);

struct Sim {
  std::unique_ptr<platform::Rc100> board;
  std::vector<std::uint32_t> latched_k;  // per output frame the pipeline ran with a config
  std::vector<int> latched_frame;
};

// This test's name as a file name: Mode_FirmwareKeys.Test_image.
std::string record_name() {
  const auto* t = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string n = std::string(t->test_suite_name()) + "." + t->name();
  for (char& ch : n)
    if (ch == '/') ch = '_';
  return n;
}

// Builds the board and simulates it to the end; r must outlive the run (it is recorded into).
// Every run leaves its bus trace (<test>.trace) and displayed frames' checksums (<test>.frames)
// for FirmwareModes.* (modes_test.cmake), which compares the image's with the host's.
void run(platform::Rc100Config c, Sim& r) {
  sc_core::sc_report_handler::set_actions(sc_core::SC_WARNING, sc_core::SC_DO_NOTHING);
  if (c.trace_bus.empty()) c.trace_bus = record_name() + ".trace";
  r.board = std::make_unique<platform::Rc100>("rc100", c);
  auto& b = *r.board;
  tlm::tlm_global_quantum::instance().set(b.vga.line_period());
  b.pipeline.on_latch.attach([&r, &b](const models::ControlRegs::Config& cfg) {
    r.latched_k.push_back(cfg.k_q16);
    r.latched_frame.push_back(int(b.regs.peek(LENSVP_REG_OUT_FRAMES)));
  });
  sc_core::sc_start();
  b.finish();  // (writes the --trace-bus file into place)
  std::ofstream frames(record_name() + ".frames");
  for (const auto& f : b.dac.frames()) frames << f.frame << " " << f.source_frame << " " << std::hex << f.checksum << std::dec << "\n";
}

// Checksum of the core's correction of input frame `src` with k (Q16.16).
std::uint64_t expected_checksum(int src, std::uint32_t k_q16) {
  models::FrameSource source("@pattern");
  const core::MagnificationLut lut;
  core::CorrectionConfig cfg;
  cfg.k = k_q16 / 65536.0;
  const cv::Mat in = source.pal_frame(src)(models::capture_window(640, 480)).clone();
  const auto want = core::correct_image(in, cfg, core::InterpVariant::cache1, lut);
  return models::fnv1a64(want.image.data, want.image.total() * want.image.elemSize());
}

}  // namespace

// Stated bound: the boot (LUT computed and loaded, registers, enable) is done within 100 us of
// reset for the host-compiled firmware (only its bus accesses take time) and within 8 ms for
// the rv32 image (the LUT's binary searches are ~180k instructions at the core's 50 MHz), so the second vsync (16.7 ms) latches the firmware's configuration; the first frame
// showing decoded video is on the DAC by 4 output frames (66.7 ms; the PAL decoder needs
// two fields before it has a frame).
TEST_P(FirmwareBoot, FirstCorrectedFrameOnTheDacWithinStatedTime) {
  Sim r;
  run(config(GetParam(), 6), r);
  const auto& b = *r.board;
  const platform::FirmwareReport fw = b.firmware_report();
  ASSERT_TRUE(fw.booted);
  EXPECT_EQ(fw.boot_result, 0);
  const bool image = GetParam() == Mode::image;
  EXPECT_LT(fw.boot_done, image ? sc_core::sc_time(8, sc_core::SC_MS) : sc_core::sc_time(100, sc_core::SC_US));
  EXPECT_GT(fw.boot_done, sc_core::SC_ZERO_TIME) << "every access takes time";
  // The boot takes longer than the time to the first vsync: output frame 0 is black, frame 1
  // is the first that runs the firmware's configuration.
  ASSERT_EQ(r.latched_frame.size(), 5u);
  EXPECT_EQ(r.latched_frame.front(), 1);
  EXPECT_EQ(b.regs.peek(LENSVP_REG_STATUS) & (LENSVP_STATUS_RUNNING | LENSVP_STATUS_ERR_MASK),
            LENSVP_STATUS_RUNNING);
  EXPECT_EQ(b.regs.peek(LENSVP_REG_FW_STATUS), LENSVP_FW_STATUS_BOOTED);
  const models::DisplayedFrame* first = nullptr;
  for (const auto& f : b.dac.frames())
    if (f.source_frame >= 0) {
      first = &f;
      break;
    }
  ASSERT_NE(first, nullptr);
  const sc_core::sc_time shown = b.vga.frame_start(first->frame + 1);
  EXPECT_LE(shown, sc_core::sc_time(66.8, sc_core::SC_MS));
  EXPECT_EQ(first->checksum, expected_checksum(first->source_frame, kK030)) << "corrected, bit for bit";
  // ID, IRQ_MASK, 256 LUT words, LUT_CTRL, CENTRE, NORM, NORM_SHIFT, K, FW_STATUS, CTRL,
  // STATUS, FW_STATUS.
  EXPECT_EQ(fw.boot_accesses, 267u);
  std::cout << "[ figures  ] boot done at " << fw.boot_done << " after " << fw.boot_accesses
            << " bus accesses; first corrected frame (output " << first->frame << ", input " << first->source_frame
            << ") complete on the DAC at " << shown << "\n";
  // Frame counting from the interrupts.
  EXPECT_GE(fw.state.vsyncs + 1, b.regs.peek(LENSVP_REG_OUT_FRAMES));
  EXPECT_GE(fw.state.vsyncs, b.regs.peek(LENSVP_REG_OUT_FRAMES) - 1);
  EXPECT_GE(fw.state.in_frames + 1, b.regs.peek(LENSVP_REG_IN_FRAMES));
  EXPECT_GT(fw.state.in_frames, 0u);
  if (image) {  // the core's own figures: it mostly sleeps, each interrupt is taken within a few cycles
    EXPECT_GT(b.rv32->instructions(), 100000u);
    EXPECT_GT(b.rv32->busy_cycles(), b.rv32->instructions());
    EXPECT_LT(b.rv32->busy_cycles(), b.rv32->clock().cycles_in(sc_core::sc_time_stamp()) / 5);
    EXPECT_EQ(b.rv32->latency_samples(), fw.interrupts);
    EXPECT_GT(b.rv32->worst_latency(), sc_core::SC_ZERO_TIME);
    EXPECT_LT(b.rv32->worst_latency(), b.rv32->clock().cycles(20));
  }
}

TEST_P(FirmwareLut, BlockRamHoldsTheCoresTable) {
  Sim r;
  run(config(GetParam(), 1), r);
  const core::MagnificationLut lut;
  for (int i = 0; i < core::MagnificationLut::kEntries; ++i)
    EXPECT_EQ(r.board->lut_ram.data()[i], lut.stored(i)) << "entry " << i;
  EXPECT_EQ(r.board->regs.peek(LENSVP_REG_LUT_CTRL), LENSVP_LUT_CTRL_VALID);
}

TEST_P(FirmwareKeys, KeyStepTakesEffectOnTheNextWholeOutputFrame) {
  auto c = config(GetParam(), 6);
  c.keys = {{40.0, '+'}};  // mid output frame 2 (33.4 .. 50.0 ms)
  Sim r;
  run(c, r);
  const platform::FirmwareReport fw = r.board->firmware_report();
  const auto& b = *r.board;
  EXPECT_EQ(fw.state.keys, 1u);
  EXPECT_EQ(fw.state.k_q16, kK030 + kStep);
  ASSERT_EQ(r.latched_k.size(), 5u);  // frames 1..5 (frame 0 is over before the boot)
  for (std::size_t i = 0; i < r.latched_k.size(); ++i)
    EXPECT_EQ(r.latched_k[i], r.latched_frame[i] < 3 ? kK030 : kK030 + kStep) << "output frame " << r.latched_frame[i];
  // Each whole frame is the core's correction with one k: the change never lands mid-frame.
  int compared = 0;
  for (const auto& f : b.dac.frames()) {
    if (f.source_frame < 0) continue;
    ASSERT_FALSE(f.torn);
    EXPECT_EQ(f.checksum, expected_checksum(f.source_frame, f.frame < 3 ? kK030 : kK030 + kStep))
        << "output frame " << f.frame;
    ++compared;
  }
  EXPECT_GE(compared, 3);
}

TEST_P(FirmwareBanks, VsyncHandOverNeverTears) {
  auto c = config(GetParam(), 16);
  c.keys = {{30.0, '+'}, {110.0, '-'}, {170.0, '+'}};
  Sim r;
  run(c, r);
  const auto& b = *r.board;
  EXPECT_EQ(b.regs.peek(LENSVP_REG_TORN_FRAMES), 0u);
  int shown = 0;
  for (const auto& f : b.dac.frames()) {
    EXPECT_FALSE(f.torn) << "output frame " << f.frame;
    shown += f.source_frame >= 0;
  }
  EXPECT_GE(shown, 12);
  EXPECT_EQ(b.regs.peek(LENSVP_REG_CTRL) & LENSVP_CTRL_SWAP, LENSVP_CTRL_SWAP) << "the firmware chose vsync swap";
}

TEST_P(FirmwareKeys, OutOfRangeKIsRefusedThePreviousKeepsRunningAndTheErrorIsVisible) {
  auto c = config(GetParam(), 6);
  c.correction.k = 0.9;
  // 0.95 and 1.0 fit (the corner pixels' r_u^2 is 0.997), 1.05 does not.
  c.keys = {{20.0, '+'}, {25.0, '+'}, {40.0, '+'}};
  Sim r;
  run(c, r);
  const platform::FirmwareReport fw = r.board->firmware_report();
  const auto& b = *r.board;
  const std::uint32_t k090 = 58982, k100 = k090 + 2 * kStep;
  EXPECT_EQ(fw.state.k_refused, 1u);
  EXPECT_EQ(fw.state.k_q16, k100);
  EXPECT_EQ(b.regs.peek(LENSVP_REG_K), k100) << "the refused k never reached the hardware";
  EXPECT_EQ(b.regs.peek(LENSVP_REG_FW_STATUS) & LENSVP_FW_STATUS_K_REFUSED, LENSVP_FW_STATUS_K_REFUSED);
  EXPECT_EQ(b.regs.peek(LENSVP_REG_STATUS) & LENSVP_STATUS_RUNNING, LENSVP_STATUS_RUNNING);
  EXPECT_EQ(b.regs.peek(LENSVP_REG_STATUS) & LENSVP_STATUS_ERR_MASK, 0u) << "the hardware never saw it";
  ASSERT_EQ(r.latched_k.size(), 5u);
  for (std::size_t i = 0; i < r.latched_k.size(); ++i)
    if (r.latched_frame[i] >= 2) {
      EXPECT_EQ(r.latched_k[i], k100) << "the previous good configuration keeps running";
    }
  for (const auto& f : b.dac.frames()) {
    if (f.source_frame >= 0 && f.frame >= 2) {
      EXPECT_EQ(f.checksum, expected_checksum(f.source_frame, k100)) << "output frame " << f.frame;
    }
  }
}

TEST_P(FirmwareKeys, MinusStepsDownAndStopsAtZero) {
  auto c = config(GetParam(), 4);
  c.correction.k = 0.05;
  c.keys = {{10.0, '-'}, {12.0, '-'}, {14.0, 'x'}, {30.0, '+'}};
  Sim r;
  run(c, r);
  const platform::FirmwareReport fw = r.board->firmware_report();
  EXPECT_EQ(fw.state.keys, 4u);
  EXPECT_EQ(fw.state.keys_ignored, 1u) << "'x' is neither + nor -";
  EXPECT_EQ(fw.state.k_refused, 0u);
  EXPECT_EQ(fw.state.k_q16, kStep);
  ASSERT_EQ(r.latched_k.size(), 3u);  // frames 1..3
  EXPECT_EQ(r.latched_k[0], 0u) << "k = 0 (identity) in frame 1";
  EXPECT_EQ(r.latched_k[1], kStep);
  EXPECT_EQ(r.latched_k[2], kStep);
}

TEST_P(FirmwareFaults, EnableBeforeLutIsCaughtNotSilentlyWrong) {
  auto c = config(GetParam(), 3);
  c.fw_fault_enable_before_lut = true;
  Sim r;
  run(c, r);
  const platform::FirmwareReport fw = r.board->firmware_report();
  const auto& b = *r.board;
  const std::uint32_t status = b.regs.peek(LENSVP_REG_STATUS);
  EXPECT_EQ(status & LENSVP_STATUS_ERR_NO_LUT, LENSVP_STATUS_ERR_NO_LUT);
  EXPECT_EQ(status & LENSVP_STATUS_RUNNING, 0u) << "the hardware refused to run on an empty table";
  EXPECT_EQ(b.regs.peek(LENSVP_REG_CTRL) & LENSVP_CTRL_ENABLE, 0u);
  EXPECT_TRUE(r.latched_k.empty()) << "no frame ran";
  EXPECT_GE(fw.state.errors, 1u) << "the firmware saw the error";
  EXPECT_EQ(b.regs.peek(LENSVP_REG_FW_STATUS) & LENSVP_FW_STATUS_HW_ERROR, LENSVP_FW_STATUS_HW_ERROR);
}

TEST_P(FirmwareTrace, BusTraceLogsEveryAccessWithItsTime) {
  auto c = config(GetParam(), 1);
  c.trace_bus = record_name() + ".log";
  Sim r;
  run(c, r);
  std::ifstream in(record_name() + ".log");
  std::string line;
  std::size_t n = 0;
  std::getline(in, line);
  EXPECT_NE(line.find(" R 0x40000000 0x4c565031"), std::string::npos) << line;  // probe: ID
  for (n = 1; std::getline(in, line);) ++n;
  EXPECT_EQ(n, r.board->firmware_report().bus_accesses);
}

// An image whose lensvp_boot_block symbol lies outside the code RAM (a damaged or crafted ELF):
// refused with one line naming the symbol and the RAM before anything is copied (it used to
// write past the RAM and corrupt the heap).  The shipped image, the symbol's value patched.
TEST(FirmwareImage, BootBlockSymbolOutsideTheCodeRamIsRefused) {
  if (std::string(LENSVP_FW_ELF).empty()) GTEST_SKIP() << "no rv32 image (riscv64-unknown-elf-gcc missing)";
  std::ifstream in(LENSVP_FW_ELF, std::ios::binary);
  std::vector<char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Elf32_Ehdr eh;
  std::memcpy(&eh, b.data(), sizeof eh);
  bool patched = false;
  for (int i = 0; i < eh.e_shnum && !patched; ++i) {
    Elf32_Shdr sh, strtab;
    std::memcpy(&sh, &b[eh.e_shoff + std::size_t(i) * eh.e_shentsize], sizeof sh);
    if (sh.sh_type != SHT_SYMTAB) continue;
    std::memcpy(&strtab, &b[eh.e_shoff + std::size_t(sh.sh_link) * eh.e_shentsize], sizeof strtab);
    for (std::size_t off = sh.sh_offset; off + sizeof(Elf32_Sym) <= sh.sh_offset + sh.sh_size; off += sizeof(Elf32_Sym)) {
      Elf32_Sym sym;
      std::memcpy(&sym, &b[off], sizeof sym);
      if (std::string(&b[strtab.sh_offset + sym.st_name]) != "lensvp_boot_block") continue;
      sym.st_value = 0x1ff0;  // 16 bytes before the end of the 8 KiB RAM: the 44-byte block runs past it
      std::memcpy(&b[off], &sym, sizeof sym);
      patched = true;
      break;
    }
  }
  ASSERT_TRUE(patched) << "no lensvp_boot_block in the image's symbol table";
  const std::string path = ::testing::TempDir() + "boot_block_outside.elf";
  std::ofstream(path, std::ios::binary).write(b.data(), std::streamsize(b.size()));
  platform::Rc100Config c;
  c.frames = 1;
  c.firmware = true;
  c.firmware_image = path;
  c.correction.k = 0.25;  // any lens option: the run's configuration goes into the boot block
  try {
    platform::Rc100 board("rc100", c);
    FAIL() << "an image whose boot block lies past the code RAM was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("symbol lensvp_boot_block at 0x1ff0 (44 bytes) is not inside the code RAM "
                                         "[0x0, 0x1fff]"),
              std::string::npos)
        << e.what();
  }
}
