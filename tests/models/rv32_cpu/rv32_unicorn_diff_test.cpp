// Differential test of the RV32IMC hart against an independent emulator, Unicorn 2 (QEMU's
// RISCV32 core, Debian's libunicorn-dev): thousands of random straight-line rv32imc sequences
// (every RV32I/M computational instruction, loads and stores of each width, forward branches and
// jumps, the compressed forms) from the same registers and memory must leave the same registers
// and memory.  Unicorn is used only where it is a faithful oracle: no traps, interrupts or CSRs.
#include <gtest/gtest.h>
#include <unicorn/unicorn.h>

#include <cstring>
#include <random>
#include <sstream>
#include <vector>

#include "rv32_cpu/rv32_core.h"
#include "rv32_encode.h"

using namespace lensvp::rv32;
namespace e = lensvp::rv32::enc;

namespace {

constexpr std::uint32_t kCodeSize = 0x10000, kData = 0x10000, kDataSize = 0x1000, kSlot = 0x400;
constexpr unsigned kS0 = 8, kSp = 2;  // data bases (never written by the sequences)

struct NoBus : Bus {
  bool load(std::uint32_t, unsigned, std::uint32_t&, std::uint64_t&) override { return false; }
  bool store(std::uint32_t, unsigned, std::uint32_t, std::uint64_t&) override { return false; }
};

// Random instruction sequences; `code` holds halfwords (a 32-bit instruction is two).
class Generator {
 public:
  explicit Generator(std::uint32_t seed) : rng_(seed) {}

  std::vector<std::uint16_t> sequence(int n) {
    std::vector<std::uint16_t> code;
    for (int k = 0; k < n; ++k) {
      if (pick(10) == 0) {  // a forward branch or jal over the next instruction
        std::vector<std::uint16_t> next;
        one(next);
        const std::int32_t off = 4 + 2 * static_cast<std::int32_t>(next.size());
        if (pick(4) == 0)
          put32(code, e::jal(dest(), off));
        else
          put32(code, e::b(off, reg(), reg(), kBranchF3[pick(6)]));
        code.insert(code.end(), next.begin(), next.end());
        ++k;
      } else {
        one(code);
      }
    }
    return code;
  }

 private:
  static constexpr std::uint32_t kBranchF3[6] = {0, 1, 4, 5, 6, 7};
  unsigned pick(unsigned n) { return std::uniform_int_distribution<unsigned>(0, n - 1)(rng_); }
  std::int32_t simm(int bits) { return static_cast<std::int32_t>(pick(1u << bits)) - (1 << (bits - 1)); }
  unsigned reg() { return pick(32); }
  unsigned dest() {  // any register but the data bases
    for (;;) {
      const unsigned r = pick(32);
      if (r != kS0 && r != kSp) return r;
    }
  }
  unsigned dest_nz() {
    for (;;) {
      const unsigned r = dest();
      if (r != 0) return r;
    }
  }
  unsigned dest_c() { return 9 + pick(7); }  // x9..x15 (x8 is a base)
  static void put32(std::vector<std::uint16_t>& c, std::uint32_t w) {
    c.push_back(static_cast<std::uint16_t>(w));
    c.push_back(static_cast<std::uint16_t>(w >> 16));
  }
  static void put16(std::vector<std::uint16_t>& c, std::uint32_t h) { c.push_back(static_cast<std::uint16_t>(h)); }

  void one(std::vector<std::uint16_t>& c) {
    static constexpr std::uint32_t alu[10][2] = {{0, 0}, {0x20, 0}, {0, 1}, {0, 2}, {0, 3},
                                                 {0, 4}, {0, 5},    {0x20, 5}, {0, 6}, {0, 7}};
    switch (pick(19)) {
      case 0: { const auto& a = alu[pick(10)]; put32(c, e::r(a[0], reg(), reg(), a[1], dest(), 0x33)); break; }
      case 1: put32(c, e::r(1, reg(), reg(), pick(8), dest(), 0x33)); break;  // M
      case 2: {
        static constexpr std::uint32_t f3[6] = {0, 2, 3, 4, 6, 7};
        put32(c, e::i(simm(12), reg(), f3[pick(6)], dest(), 0x13));
        break;
      }
      case 3: {
        const unsigned k = pick(3);
        put32(c, e::i(static_cast<std::int32_t>(pick(32) | (k == 2 ? 0x400u : 0u)), reg(), k == 0 ? 1 : 5, dest(), 0x13));
        break;
      }
      case 4: put32(c, e::u(pick(1u << 20), dest(), pick(2) ? 0x37 : 0x17)); break;
      case 5: {  // load: base s0 or sp, aligned offset inside the data
        static constexpr std::uint32_t f3[5] = {0, 1, 2, 4, 5};
        static constexpr unsigned size[5] = {1, 2, 4, 1, 2};
        const unsigned k = pick(5);
        const unsigned base = pick(2) ? kS0 : kSp;
        put32(c, e::i(static_cast<std::int32_t>(pick(0x7F0 / size[k]) * size[k]) - (base == kSp ? 0x400 : 0), base,
                      f3[k], dest(), 0x03));
        break;
      }
      case 6: {
        const unsigned k = pick(3), size = 1u << k;
        const unsigned base = pick(2) ? kS0 : kSp;
        put32(c, e::s(static_cast<std::int32_t>(pick(0x7F0 / size) * size) - (base == kSp ? 0x400 : 0), reg(), base, k));
        break;
      }
      case 7: {  // c.addi
        const std::int32_t imm = simm(6);
        put16(c, (static_cast<std::uint32_t>(imm >> 5) & 1) << 12 | dest_nz() << 7 | (static_cast<std::uint32_t>(imm) & 0x1F) << 2 | 1);
        break;
      }
      case 8: {  // c.li
        const std::int32_t imm = simm(6);
        put16(c, 2u << 13 | (static_cast<std::uint32_t>(imm >> 5) & 1) << 12 | dest_nz() << 7 |
                     (static_cast<std::uint32_t>(imm) & 0x1F) << 2 | 1);
        break;
      }
      case 9: {  // c.lui (nonzero)
        std::int32_t imm = 0;
        while (imm == 0) imm = simm(6);
        put16(c, 3u << 13 | (static_cast<std::uint32_t>(imm >> 5) & 1) << 12 | dest_nz() << 7 |
                     (static_cast<std::uint32_t>(imm) & 0x1F) << 2 | 1);
        break;
      }
      case 10: {  // c.srli, c.srai (shamt 1..31), c.andi
        const unsigned k = pick(3);
        const unsigned rdp = dest_c() - 8;
        if (k < 2)
          put16(c, 4u << 13 | k << 10 | rdp << 7 | (1 + pick(31)) << 2 | 1);
        else {
          const std::int32_t imm = simm(6);
          put16(c, 4u << 13 | (static_cast<std::uint32_t>(imm >> 5) & 1) << 12 | 2u << 10 | rdp << 7 |
                       (static_cast<std::uint32_t>(imm) & 0x1F) << 2 | 1);
        }
        break;
      }
      case 11: put16(c, 4u << 13 | 3u << 10 | (dest_c() - 8) << 7 | pick(4) << 5 | pick(8) << 2 | 1); break;  // c.sub..c.and
      case 12: put16(c, dest_nz() << 7 | (1 + pick(31)) << 2 | 2); break;                                     // c.slli
      case 13: put16(c, 4u << 13 | dest_nz() << 7 | (1 + pick(31)) << 2 | 2); break;                          // c.mv
      case 14: put16(c, 4u << 13 | 1u << 12 | dest_nz() << 7 | (1 + pick(31)) << 2 | 2); break;               // c.add
      case 15: {  // c.lw / c.sw off s0
        const unsigned u = 4 * pick(32);
        const std::uint32_t f = ((u >> 3) & 7) << 10 | 0u << 7 | ((u >> 2) & 1) << 6 | ((u >> 6) & 1) << 5;
        if (pick(2))
          put16(c, 2u << 13 | f | (dest_c() - 8) << 2);
        else
          put16(c, 6u << 13 | f | pick(8) << 2);
        break;
      }
      case 16: {  // c.lwsp / c.swsp
        const unsigned u = 4 * pick(64);
        if (pick(2))
          put16(c, 2u << 13 | ((u >> 5) & 1) << 12 | dest_nz() << 7 | ((u >> 2) & 7) << 4 | ((u >> 6) & 3) << 2 | 2);
        else
          put16(c, 6u << 13 | ((u >> 2) & 0xF) << 9 | ((u >> 6) & 3) << 7 | reg() << 2 | 2);
        break;
      }
      case 17: {  // c.addi4spn
        const unsigned u = 4 * (1 + pick(255));
        put16(c, ((u >> 4) & 3) << 11 | ((u >> 6) & 0xF) << 7 | ((u >> 2) & 1) << 6 | ((u >> 3) & 1) << 5 |
                     (dest_c() - 8) << 2);
        break;
      }
      default: put32(c, e::addi(dest(), reg(), simm(12))); break;
    }
  }

  std::mt19937 rng_;
};

}  // namespace

TEST(Rv32Unicorn, RandomStraightLineSequencesLeaveTheSameRegistersAndMemory) {
  uc_engine* uc = nullptr;
  ASSERT_EQ(uc_open(UC_ARCH_RISCV, UC_MODE_RISCV32, &uc), UC_ERR_OK);
  ASSERT_EQ(uc_mem_map(uc, 0, kCodeSize, UC_PROT_ALL), UC_ERR_OK);
  ASSERT_EQ(uc_mem_map(uc, kData, 0x10000, UC_PROT_ALL), UC_ERR_OK);

  NoBus bus;
  std::vector<std::uint8_t> ram(kData + 0x10000, 0);
  Core core(bus);
  core.set_ram(ram.data(), 0, static_cast<std::uint32_t>(ram.size()));

  constexpr int kSequences = 3000, kLength = 48;
  std::uint64_t instructions = 0;
  for (int s = 0; s < kSequences; ++s) {
    const std::uint32_t seed = 1000 + static_cast<std::uint32_t>(s);
    std::mt19937 init(seed);
    Generator gen(seed);
    const std::vector<std::uint16_t> code = gen.sequence(kLength);
    const std::uint32_t base = (s % (kCodeSize / kSlot)) * kSlot;
    const std::uint32_t end = base + 2 * static_cast<std::uint32_t>(code.size());
    ASSERT_LE(end - base, kSlot);
    std::vector<std::uint8_t> data(kDataSize);
    for (auto& b : data) b = static_cast<std::uint8_t>(init());
    std::uint32_t x[32];
    for (auto& r : x) r = init();
    x[0] = 0;
    x[kS0] = kData;
    x[kSp] = kData + 0x800;

    // Unicorn
    ASSERT_EQ(uc_mem_write(uc, base, code.data(), 2 * code.size()), UC_ERR_OK);
    uc_ctl_remove_cache(uc, base, base + kSlot);
    ASSERT_EQ(uc_mem_write(uc, kData, data.data(), data.size()), UC_ERR_OK);
    for (int r = 1; r < 32; ++r) uc_reg_write(uc, UC_RISCV_REG_X1 + r - 1, &x[r]);
    ASSERT_EQ(uc_emu_start(uc, base, end, 0, 0), UC_ERR_OK) << "seed " << seed;
    // Ours
    core.reset(base);
    std::memcpy(&ram[base], code.data(), 2 * code.size());
    std::memcpy(&ram[kData], data.data(), data.size());
    core.invalidate_decoded();
    for (int r = 1; r < 32; ++r) core.set_reg(r, x[r]);
    for (int guard = 0; core.pc() != end && guard < 4 * kLength; ++guard) core.step();
    ASSERT_EQ(core.pc(), end) << "seed " << seed;
    ASSERT_EQ(core.traps_taken(), 0u) << "seed " << seed;
    instructions += core.instructions();

    std::ostringstream diff;
    for (int r = 1; r < 32; ++r) {
      std::uint32_t want = 0;
      uc_reg_read(uc, UC_RISCV_REG_X1 + r - 1, &want);
      if (want != core.reg(r)) diff << " x" << r << ": unicorn " << std::hex << want << " core " << core.reg(r) << std::dec;
    }
    std::vector<std::uint8_t> uc_data(kDataSize);
    uc_mem_read(uc, kData, uc_data.data(), uc_data.size());
    if (std::memcmp(uc_data.data(), &ram[kData], kDataSize) != 0) diff << " data memory differs";
    ASSERT_TRUE(diff.str().empty()) << "seed " << seed << ":" << diff.str();
  }
  uc_close(uc);
  std::cout << "[ figures  ] " << kSequences << " sequences, " << instructions << " instructions agree with Unicorn\n";
  EXPECT_GT(instructions, std::uint64_t(kSequences) * kLength / 2);
}
