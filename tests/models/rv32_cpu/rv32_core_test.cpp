// The RV32IMC hart alone (no SystemC): each instruction group, the CSRs, every trap, interrupts,
// wfi and the cycle table.  Programs are encoded with rv32_encode.h; compressed encodings and
// their expansions come from the GNU assembler (riscv64-unknown-elf-as, -M no-aliases).
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <vector>

#include "rv32_cpu/rv32_core.h"
#include "rv32_encode.h"

using namespace lensvp::rv32;
namespace e = lensvp::rv32::enc;

namespace {

constexpr std::uint32_t kDev = 0x40000000, kDevSize = 0x100, kDevCycles = 3;

// Devices: a word array at kDev (each access kDevCycles); anything else outside the RAM answers an error.
struct TestBus : Bus {
  std::map<std::uint32_t, std::uint32_t> words;
  int accesses = 0;
  bool load(std::uint32_t addr, unsigned size, std::uint32_t& v, std::uint64_t& cycles) override {
    if (addr - kDev >= kDevSize) return false;
    v = words[addr & ~3u] >> (8 * (addr & 3));
    if (size < 4) v &= (1u << (8 * size)) - 1;
    cycles += kDevCycles;
    ++accesses;
    return true;
  }
  bool store(std::uint32_t addr, unsigned size, std::uint32_t v, std::uint64_t& cycles) override {
    if (addr - kDev >= kDevSize) return false;
    std::uint32_t& w = words[addr & ~3u];
    const unsigned sh = 8 * (addr & 3);
    const std::uint32_t mask = (size == 4 ? ~0u : (1u << (8 * size)) - 1) << sh;
    w = (w & ~mask) | ((v << sh) & mask);
    cycles += kDevCycles;
    ++accesses;
    return true;
  }
};

struct Hart {
  TestBus bus;
  std::vector<std::uint8_t> ram = std::vector<std::uint8_t>(0x10000, 0);
  Core core{bus};
  Hart() {
    core.set_ram(ram.data(), 0, static_cast<std::uint32_t>(ram.size()));
    core.reset(0);
  }
  void put(std::uint32_t at, std::initializer_list<std::uint32_t> insns) {
    for (std::uint32_t w : insns) {
      std::memcpy(&ram[at], &w, 4);
      at += 4;
    }
    core.invalidate_decoded();
  }
  void put16(std::uint32_t at, std::initializer_list<std::uint16_t> insns) {
    for (std::uint16_t h : insns) {
      std::memcpy(&ram[at], &h, 2);
      at += 2;
    }
    core.invalidate_decoded();
  }
  void steps(int n) {
    for (int k = 0; k < n; ++k) core.step();
  }
  std::uint32_t csr(std::uint32_t c) const {
    std::uint32_t v = 0;
    EXPECT_TRUE(core.read_csr(c, v)) << std::hex << c;
    return v;
  }
  std::uint32_t word(std::uint32_t at) const {
    std::uint32_t w;
    std::memcpy(&w, &ram[at], 4);
    return w;
  }
};

constexpr std::uint32_t kHandler = 0x800;

// A hart whose trap vector is kHandler (a loop of nops there).
struct TrapHart : Hart {
  TrapHart() { core.write_csr(kCsrMtvec, kHandler); }
};

}  // namespace

TEST(Rv32Alu, RegisterRegisterAndImmediateOperations) {
  Hart h;
  h.core.set_reg(1, 0x80000005u);
  h.core.set_reg(2, 3);
  h.put(0, {e::add(3, 1, 2), e::r(0x20, 2, 1, 0, 4, 0x33), e::r(0, 2, 1, 1, 5, 0x33), e::r(0, 2, 1, 2, 6, 0x33),
            e::r(0, 2, 1, 3, 7, 0x33), e::r(0, 2, 1, 4, 8, 0x33), e::r(0, 2, 1, 5, 9, 0x33),
            e::r(0x20, 2, 1, 5, 10, 0x33), e::r(0, 2, 1, 6, 11, 0x33), e::r(0, 2, 1, 7, 12, 0x33)});
  h.steps(10);
  EXPECT_EQ(h.core.reg(3), 0x80000008u);   // add
  EXPECT_EQ(h.core.reg(4), 0x80000002u);   // sub
  EXPECT_EQ(h.core.reg(5), 0x00000028u);   // sll
  EXPECT_EQ(h.core.reg(6), 1u);            // slt: negative < 3
  EXPECT_EQ(h.core.reg(7), 0u);            // sltu
  EXPECT_EQ(h.core.reg(8), 0x80000006u);   // xor
  EXPECT_EQ(h.core.reg(9), 0x10000000u);   // srl
  EXPECT_EQ(h.core.reg(10), 0xF0000000u);  // sra
  EXPECT_EQ(h.core.reg(11), 0x80000007u);  // or
  EXPECT_EQ(h.core.reg(12), 0x00000001u);  // and
  h.core.set_pc(0x100);
  h.put(0x100, {e::addi(3, 1, -6), e::i(-1, 2, 2, 4, 0x13), e::i(-1, 2, 3, 5, 0x13), e::i(0x7FF, 1, 4, 6, 0x13),
                e::i(0x0F0, 1, 6, 7, 0x13), e::i(0x00F, 1, 7, 8, 0x13), e::i(4, 1, 1, 9, 0x13),
                e::i(4, 1, 5, 10, 0x13), e::i(0x400 | 4, 1, 5, 11, 0x13), e::lui(12, 0xABCDE),
                e::u(0x00001, 13, 0x17), e::addi(0, 1, 1)});
  h.steps(12);
  EXPECT_EQ(h.core.reg(3), 0x7FFFFFFFu);   // addi wraps
  EXPECT_EQ(h.core.reg(4), 0u);            // slti 3 < -1: no
  EXPECT_EQ(h.core.reg(5), 1u);            // sltiu 3 < 0xFFFFFFFF
  EXPECT_EQ(h.core.reg(6), 0x800007FAu);   // xori
  EXPECT_EQ(h.core.reg(7), 0x800000F5u);   // ori
  EXPECT_EQ(h.core.reg(8), 0x00000005u);   // andi
  EXPECT_EQ(h.core.reg(9), 0x00000050u);   // slli
  EXPECT_EQ(h.core.reg(10), 0x08000000u);  // srli
  EXPECT_EQ(h.core.reg(11), 0xF8000000u);  // srai
  EXPECT_EQ(h.core.reg(12), 0xABCDE000u);  // lui
  EXPECT_EQ(h.core.reg(13), 0x1128u);      // auipc at 0x128
  EXPECT_EQ(h.core.reg(0), 0u) << "x0 stays 0";
}

TEST(Rv32Branch, EveryConditionTakenAndNotAndTheJumpsLink) {
  // Each branch: taken to +8 (skipping an addi x20), or falling through to it.
  struct Case { std::uint32_t f3; std::uint32_t a, b; bool taken; };
  const Case cases[] = {{0, 5, 5, true},  {0, 5, 6, false}, {1, 5, 6, true},  {1, 5, 5, false},
                        {4, ~0u, 1, true}, {4, 1, ~0u, false}, {5, 1, ~0u, true}, {5, ~0u, 1, false},
                        {6, 1, ~0u, true}, {6, ~0u, 1, false}, {7, ~0u, 1, true}, {7, 1, ~0u, false}};
  for (const Case& c : cases) {
    Hart h;
    h.core.set_reg(1, c.a);
    h.core.set_reg(2, c.b);
    h.put(0, {e::b(8, 2, 1, c.f3), e::addi(20, 0, 1), e::addi(21, 0, 1)});
    h.steps(1);
    EXPECT_EQ(h.core.pc(), c.taken ? 8u : 4u) << "funct3 " << c.f3 << " a " << c.a << " b " << c.b;
    EXPECT_EQ(h.core.cycles(), c.taken ? 2u : 1u) << "branch cycles";
  }
  Hart h;
  h.core.set_reg(5, 0x201);
  h.put(0, {e::jal(1, 0x100)});
  h.put(0x100, {e::i(0x10, 5, 0, 6, 0x67)});  // jalr x6, 0x10(x5): target 0x211 & ~1
  h.steps(2);
  EXPECT_EQ(h.core.reg(1), 4u);
  EXPECT_EQ(h.core.reg(6), 0x104u);
  EXPECT_EQ(h.core.pc(), 0x210u);
  h.put(0x210, {e::jal(0, -0x210)});
  h.steps(1);
  EXPECT_EQ(h.core.pc(), 0u) << "backward jal";
}

TEST(Rv32LoadStore, WidthsSignExtensionAndDevices) {
  Hart h;
  h.core.set_reg(1, 0x1000);
  h.core.set_reg(2, 0xCAFEF00Du);
  h.put(0, {e::sw(2, 1, 0), e::i(0, 1, 0, 3, 0x03), e::i(0, 1, 4, 4, 0x03), e::i(2, 1, 1, 5, 0x03),
            e::i(2, 1, 5, 6, 0x03), e::lw(7, 1, 0), e::s(5, 2, 1, 0), e::s(6, 2, 1, 1), e::lw(8, 1, 4)});
  h.steps(9);
  EXPECT_EQ(h.word(0x1000), 0xCAFEF00Du);
  EXPECT_EQ(h.core.reg(3), 0x0000000Du);  // lb 0x0D
  EXPECT_EQ(h.core.reg(4), 0x0000000Du);  // lbu
  EXPECT_EQ(h.core.reg(5), 0xFFFFCAFEu);  // lh sign-extends
  EXPECT_EQ(h.core.reg(6), 0x0000CAFEu);  // lhu
  EXPECT_EQ(h.core.reg(7), 0xCAFEF00Du);
  EXPECT_EQ(h.core.reg(8), 0xF00D0D00u) << "sb at +5, sh at +6";
  // A device word: through the bus, with its cycles.
  Hart d;
  d.core.set_reg(1, kDev);
  d.core.set_reg(2, 0x12345678);
  d.put(0, {e::sw(2, 1, 8), e::lw(3, 1, 8)});
  d.steps(2);
  EXPECT_EQ(d.core.reg(3), 0x12345678u);
  EXPECT_EQ(d.bus.accesses, 2);
  EXPECT_EQ(d.core.cycles(), 2 * (2 + kDevCycles));
}

TEST(Rv32MulDiv, ProductsQuotientsAndTheSpecialCases) {
  struct Case { std::uint32_t f3, a, b, want; };
  const Case cases[] = {
      {0, 7, 6, 42},                       {0, 0xFFFFFFFFu, 3, 0xFFFFFFFDu},
      {1, 0xFFFFFFFFu, 0xFFFFFFFFu, 0},    {1, 0x80000000u, 0x80000000u, 0x40000000u},
      {2, 0xFFFFFFFFu, 0xFFFFFFFFu, 0xFFFFFFFFu}, {3, 0xFFFFFFFFu, 0xFFFFFFFFu, 0xFFFFFFFEu},
      {4, static_cast<std::uint32_t>(-7), 2, static_cast<std::uint32_t>(-3)},
      {4, 5, 0, 0xFFFFFFFFu},              {4, 0x80000000u, 0xFFFFFFFFu, 0x80000000u},
      {5, 0xFFFFFFFFu, 2, 0x7FFFFFFFu},    {5, 5, 0, 0xFFFFFFFFu},
      {6, static_cast<std::uint32_t>(-7), 2, static_cast<std::uint32_t>(-1)},
      {6, 5, 0, 5},                        {6, 0x80000000u, 0xFFFFFFFFu, 0},
      {7, 7, 3, 1},                        {7, 5, 0, 5}};
  for (const Case& c : cases) {
    Hart h;
    h.core.set_reg(1, c.a);
    h.core.set_reg(2, c.b);
    h.put(0, {e::r(1, 2, 1, c.f3, 3, 0x33)});
    h.steps(1);
    EXPECT_EQ(h.core.reg(3), c.want) << "funct3 " << c.f3 << " " << c.a << ", " << c.b;
    EXPECT_EQ(h.core.cycles(), c.f3 < 4 ? 1u : 34u) << "mul 1 cycle, div 34";
  }
}

TEST(Rv32Compressed, EveryRv32cInstructionDecodesAsItsExpansion) {
  const std::uint16_t c[] = {0x0800, 0x41c8, 0xc690, 0x0001, 0x1575, 0x2081, 0x57e5, 0x7139, 0x677d,
                             0x808d, 0x867d, 0x9afd, 0x8c05, 0x8d2d, 0x8e55, 0x8f7d, 0xb7c5, 0xc901,
                             0xfce5, 0x0296, 0x40b2, 0x8082, 0x851a, 0x9002, 0x9382, 0x994e, 0xde52};
  // The expansions at the same addresses (jal/branch offsets are pc-relative).
  const std::uint32_t x[] = {0x01010413, 0x0045a503, 0x00c6a423, 0x00000013, 0xffd50513, 0x040000ef, 0xff900793,
                             0xfc010113, 0x0001f737, 0x0034d493, 0x41f65613, 0xfff6f693, 0x40940433, 0x00b54533,
                             0x00d66633, 0x00f77733, 0xfe1ff06f, 0x00050863, 0xfe049ce3, 0x00529293, 0x00c12083,
                             0x00008067, 0x00600533, 0x00100073, 0x000380e7, 0x01390933, 0x03412e23};
  static_assert(sizeof c / sizeof c[0] == sizeof x / sizeof x[0]);
  for (std::size_t k = 0; k < sizeof c / sizeof c[0]; ++k) {
    const Core::Decoded a = Core::decode(c[k]), b = Core::decode(x[k]);
    EXPECT_FALSE(Core::is_illegal(a)) << std::hex << c[k];
    EXPECT_EQ(a.len, 2) << std::hex << c[k];
    EXPECT_EQ(a.op, b.op) << std::hex << c[k];
    EXPECT_EQ(a.rd, b.rd) << std::hex << c[k];
    EXPECT_EQ(a.rs1, b.rs1) << std::hex << c[k];
    EXPECT_EQ(a.rs2, b.rs2) << std::hex << c[k];
    EXPECT_EQ(a.imm, b.imm) << std::hex << c[k];
  }
  // Reserved and floating-point encodings are illegal.
  for (std::uint16_t bad : {0x0000, 0x0004 /* addi4spn 0 */, 0x6101 /* addi16sp 0 */, 0x6001 /* lui 0 */,
                            0x8002 /* jr x0 */, 0x4002 /* lwsp x0 */, 0x2000 /* fld */, 0x6000 /* flw */,
                            0x9001 /* srli shamt[5] */, 0x1002 /* slli shamt[5] */, 0x9c01 /* subw */})
    EXPECT_TRUE(Core::is_illegal(Core::decode(bad))) << std::hex << bad;
  // Executed: c.li, c.addi, c.mv, c.add in a row.
  Hart h;
  h.put16(0, {0x57e5 /* c.li a5,-7 */, 0x1575 /* c.addi a0,-3 */, 0x851a /* c.mv a0,t1 */, 0x994e /* c.add s2,s3 */});
  h.core.set_reg(6, 11);
  h.core.set_reg(18, 1);
  h.core.set_reg(19, 2);
  h.steps(4);
  EXPECT_EQ(h.core.reg(15), static_cast<std::uint32_t>(-7));
  EXPECT_EQ(h.core.reg(10), 11u);
  EXPECT_EQ(h.core.reg(18), 3u);
  EXPECT_EQ(h.core.pc(), 8u);
}

TEST(Rv32Csr, ReadWriteSetClearAndTheMachineRegisters) {
  Hart h;
  h.core.set_reg(1, 0xF0F0);
  h.put(0, {e::csrrw(2, kCsrMscratch, 1), e::csrrsi(3, kCsrMscratch, 0x0F), e::csrrc(4, kCsrMscratch, 1),
            e::csrrwi(5, kCsrMscratch, 0x15), e::csrrci(6, kCsrMscratch, 0x01), e::csrrs(7, kCsrMscratch, 0),
            e::csrrs(8, kCsrMisa, 0), e::csrrs(9, kCsrMhartid, 0), e::csrrs(10, kCsrMinstret, 0),
            e::csrrs(11, kCsrMcycle, 0), e::csrrs(12, kCsrMstatus, 0)});
  h.steps(11);
  EXPECT_EQ(h.core.reg(2), 0u);
  EXPECT_EQ(h.core.reg(3), 0xF0F0u);
  EXPECT_EQ(h.core.reg(4), 0xF0FFu);
  EXPECT_EQ(h.core.reg(5), 0x000Fu);
  EXPECT_EQ(h.core.reg(6), 0x15u);
  EXPECT_EQ(h.core.reg(7), 0x14u);
  EXPECT_EQ(h.core.reg(8), kMisaRv32imc);
  EXPECT_EQ(h.core.reg(8), 0x40001104u) << "MXL=32, I, M, C";
  EXPECT_EQ(h.core.reg(9), 0u);
  EXPECT_EQ(h.core.reg(10), 8u) << "minstret: instructions retired before this one";
  EXPECT_EQ(h.core.reg(11), 9u) << "mcycle: one cycle each so far";
  EXPECT_EQ(h.core.reg(12), kMstatusMpp) << "machine mode only";
  // mcycle/minstret are simulated counts: the same program gives the same figures every run.
  Hart again;
  again.put(0, {e::csrrs(11, kCsrMcycle, 0)});
  again.steps(1);
  EXPECT_EQ(again.core.reg(11), 0u);
}

TEST(Rv32Trap, EcallEbreakAndIllegalInstructions) {
  struct Case { std::uint32_t insn; std::uint32_t cause; bool tval_is_pc; bool tval_is_insn; };
  const Case cases[] = {{e::kEcall, kEcallFromM, false, false},
                        {e::kEbreak, kBreakpoint, true, false},
                        {0x00002007u /* flw: F */, kIllegalInstruction, false, true},
                        {0x0000100Fu /* fence.i: Zifencei */, kIllegalInstruction, false, true},
                        {0x0805202Fu /* amoswap.w: A */, kIllegalInstruction, false, true},
                        {0x02000053u /* fadd.d: D */, kIllegalInstruction, false, true},
                        {0xFFFFFFFFu, kIllegalInstruction, false, true},
                        {e::csrrs(1, 0x7C0, 0) /* no such CSR */, kIllegalInstruction, false, true},
                        {e::csrrw(0, kCsrMhartid, 1) /* read-only */, kIllegalInstruction, false, true}};
  for (const Case& c : cases) {
    TrapHart h;
    h.core.write_csr(kCsrMstatus, kMstatusMie);
    h.put(0x40, {c.insn});
    h.core.set_pc(0x40);
    h.steps(1);
    EXPECT_EQ(h.core.pc(), kHandler) << std::hex << c.insn;
    EXPECT_EQ(h.csr(kCsrMcause), c.cause) << std::hex << c.insn;
    EXPECT_EQ(h.csr(kCsrMepc), 0x40u) << std::hex << c.insn;
    EXPECT_EQ(h.csr(kCsrMtval), c.tval_is_pc ? 0x40u : c.tval_is_insn ? c.insn : 0u) << std::hex << c.insn;
    EXPECT_EQ(h.csr(kCsrMstatus) & (kMstatusMie | kMstatusMpie), kMstatusMpie) << "MIE saved in MPIE";
    EXPECT_EQ(h.core.instructions(), 0u) << "a trapping instruction does not retire";
  }
  // mret returns to mepc + 4 set by the handler and restores MIE.
  TrapHart h;
  h.core.write_csr(kCsrMstatus, kMstatusMie);
  h.put(0, {e::kEcall, e::addi(1, 0, 7)});
  h.put(kHandler, {e::csrrs(5, kCsrMepc, 0), e::addi(5, 5, 4), e::csrrw(0, kCsrMepc, 5), e::kMret});
  h.steps(6);
  EXPECT_EQ(h.core.reg(1), 7u);
  EXPECT_EQ(h.csr(kCsrMstatus) & kMstatusMie, kMstatusMie);
  // c.ebreak
  TrapHart c;
  c.put16(0, {0x9002});
  c.steps(1);
  EXPECT_EQ(c.csr(kCsrMcause), kBreakpoint);
}

TEST(Rv32Trap, MisalignedAndAccessFaults) {
  struct Case { std::uint32_t insn; std::uint32_t base; std::uint32_t cause; std::uint32_t tval; };
  const Case cases[] = {{e::lw(1, 2, 2), 0x1000, kLoadMisaligned, 0x1002},
                        {e::i(1, 2, 1, 1, 0x03) /* lh +1 */, 0x1000, kLoadMisaligned, 0x1001},
                        {e::sw(1, 2, 1), 0x1000, kStoreMisaligned, 0x1001},
                        {e::s(3, 1, 2, 1) /* sh +3 */, 0x1000, kStoreMisaligned, 0x1003},
                        {e::lw(1, 2, 0), 0x20000000, kLoadAccessFault, 0x20000000},
                        {e::sw(1, 2, 0), 0x20000000, kStoreAccessFault, 0x20000000},
                        {e::lw(1, 2, 0), kDev + kDevSize, kLoadAccessFault, kDev + kDevSize}};
  for (const Case& c : cases) {
    TrapHart h;
    h.core.set_reg(2, c.base);
    h.core.set_reg(1, 0x55);
    h.put(0, {c.insn});
    h.steps(1);
    EXPECT_EQ(h.csr(kCsrMcause), c.cause) << std::hex << c.insn;
    EXPECT_EQ(h.csr(kCsrMtval), c.tval) << std::hex << c.insn;
    EXPECT_EQ(h.csr(kCsrMepc), 0u);
    EXPECT_EQ(h.core.reg(1), 0x55u) << "no write-back";
    EXPECT_EQ(h.core.pc(), kHandler);
  }
  // Fetch outside the RAM: instruction access fault.
  TrapHart f;
  f.put(0, {e::lui(5, 0x30000), e::i(0, 5, 0, 0, 0x67)});  // jalr x0, 0(x5) -> 0x30000000
  f.steps(3);
  EXPECT_EQ(f.csr(kCsrMcause), kFetchAccessFault);
  EXPECT_EQ(f.csr(kCsrMepc), 0x30000000u);
  EXPECT_EQ(f.core.pc(), kHandler);
  // With C switched off in misa, a jump to a 2-aligned address is a misaligned fetch.
  TrapHart m;
  m.core.write_csr(kCsrMisa, kMisaRv32imc & ~(1u << ('C' - 'A')));
  m.put(0, {e::jal(0, 0x102)});
  m.steps(1);
  EXPECT_EQ(m.csr(kCsrMcause), kFetchMisaligned);
  EXPECT_EQ(m.csr(kCsrMtval), 0x102u);
  EXPECT_EQ(m.csr(kCsrMepc), 0u) << "reported on the jump";
}

TEST(Rv32Interrupt, PendingAndEnabledTrapsWithPriorityAndVectoring) {
  TrapHart h;
  h.put(0, {e::addi(1, 0, 1), e::addi(1, 1, 1), e::addi(1, 1, 1)});
  h.core.set_pending(kMtip, true);
  h.core.set_pending(kMeip, true);
  h.steps(1);
  EXPECT_EQ(h.core.pc(), 4u) << "mie and mstatus.MIE are 0: nothing taken";
  h.core.write_csr(kCsrMie, kMeip | kMtip);
  h.steps(1);
  EXPECT_EQ(h.core.pc(), 8u) << "mstatus.MIE still 0";
  h.core.write_csr(kCsrMstatus, kMstatusMie);
  h.steps(1);
  EXPECT_EQ(h.core.pc(), kHandler);
  EXPECT_EQ(h.csr(kCsrMcause), kInterruptBit | kMachineExternal) << "MEI before MTI";
  EXPECT_EQ(h.csr(kCsrMepc), 8u) << "the next instruction to run";
  EXPECT_EQ(h.csr(kCsrMtval), 0u);
  EXPECT_EQ(h.csr(kCsrMip), kMeip | kMtip);
  EXPECT_EQ(h.core.interrupts_taken(kMachineExternal), 1u);
  // Vectored mode: base + 4 * cause.
  TrapHart v;
  v.core.write_csr(kCsrMtvec, 0x400 | 1);
  v.core.write_csr(kCsrMie, kMtip);
  v.core.write_csr(kCsrMstatus, kMstatusMie);
  v.core.set_pending(kMtip, true);
  v.steps(1);
  EXPECT_EQ(v.core.pc(), 0x400u + 4 * kMachineTimer);
  EXPECT_EQ(v.csr(kCsrMcause), kInterruptBit | kMachineTimer);
}

TEST(Rv32Wfi, StopsWhenNothingIsPendingAndWakesOnAPendingInterrupt) {
  Hart h;
  h.put(0, {e::kWfi, e::addi(1, 0, 1)});
  EXPECT_EQ(h.core.run(1000), Core::Stop::wfi);
  EXPECT_EQ(h.core.pc(), 4u) << "resumes after the wfi";
  // Pending but globally disabled: wfi falls through, no trap.
  Hart p;
  p.put(0, {e::kWfi, e::addi(1, 0, 1), e::kWfi});
  p.core.write_csr(kCsrMie, kMeip);
  p.core.set_pending(kMeip, true);
  EXPECT_EQ(p.core.run(3), Core::Stop::limit);
  EXPECT_EQ(p.core.reg(1), 1u);
  EXPECT_EQ(p.core.traps_taken(), 0u);
}

TEST(Rv32Timing, CyclesFollowTheTable) {
  Hart h;
  h.core.set_reg(1, 0x1000);
  h.core.set_reg(2, 10);
  // 10 x (addi, bne taken except the last), then lw, sw, div, jal.
  h.put(0, {e::addi(2, 2, -1), e::bne(2, 0, -4), e::lw(3, 1, 0), e::sw(3, 1, 4), e::r(1, 2, 1, 4, 4, 0x33),
            e::jal(0, 4)});
  h.core.run(10 * 1 + 9 * 2 + 1 + 2 + 2 + 34 + 2);
  EXPECT_EQ(h.core.pc(), 0x18u);
  EXPECT_EQ(h.core.instructions(), 20u + 4u);
  EXPECT_EQ(h.core.cycles(), 10u + 9u * 2 + 1 + 2 + 2 + 34 + 2);
  // A trap entry costs its cycles; the handler's first instruction issues after them.
  TrapHart t;
  t.put(0, {e::kEcall});
  t.steps(1);
  EXPECT_EQ(t.core.cycles(), CycleTable{}.trap);
  EXPECT_EQ(t.core.last_trap_cycle(), CycleTable{}.trap);
}

TEST(Rv32Decode, CodeWrittenByAStoreIsFetchedAnew) {
  Hart h;
  h.core.set_reg(1, 0x20);
  h.core.set_reg(2, e::addi(5, 0, 42));
  h.put(0, {e::jal(0, 0x20)});
  h.put(0x20, {e::addi(5, 0, 1), e::jal(0, -0x20 + -4)});
  h.put(0x40, {});
  h.steps(3);  // jal, addi 1, jal back to 0 ... then overwrite 0x20 and run it again
  EXPECT_EQ(h.core.reg(5), 1u);
  h.core.set_pc(0x100);
  h.put(0x100, {e::sw(2, 1, 0), e::jal(0, -0xE4)});  // to 0x20
  h.steps(3);
  EXPECT_EQ(h.core.reg(5), 42u);
}

TEST(Rv32Debug, BreakpointStopsBeforeTheInstructionAndResumes) {
  Hart h;
  h.put(0, {e::addi(1, 0, 1), e::addi(1, 1, 1), e::addi(1, 1, 1)});
  h.core.add_breakpoint(4);
  EXPECT_EQ(h.core.run(100), Core::Stop::breakpoint);
  EXPECT_EQ(h.core.pc(), 4u);
  EXPECT_EQ(h.core.reg(1), 1u);
  h.core.resume_over_breakpoint();
  h.core.remove_breakpoint(4);
  h.core.run(h.core.cycles() + 2);
  EXPECT_EQ(h.core.reg(1), 3u);
}

// Memory protection (set_ram_permissions): what the granules refuse is an access fault at the
// access, with the denial recorded; what they allow runs as before.
TEST(Rv32Protection, ReadOnlyCodeNoExecuteDataAndAGuard) {
  TrapHart h;
  std::vector<std::uint8_t> perm(h.ram.size() / 4, Core::kPermR | Core::kPermW);
  for (std::uint32_t a = 0; a < 0x100; a += 4) perm[a / 4] = Core::kPermR | Core::kPermX;    // code
  for (std::uint32_t a = kHandler; a < kHandler + 0x40; a += 4) perm[a / 4] = Core::kPermR | Core::kPermX;
  for (std::uint32_t a = 0x3000; a < 0x3100; a += 4) perm[a / 4] = 0;                         // guard
  h.core.set_ram_permissions(perm);
  h.core.set_reg(2, 0x2000);
  h.core.set_reg(3, 0x3010);
  h.put(0, {e::sw(1, 2, 0), e::lw(4, 2, 0), e::sw(1, 0, 0x40), e::lw(5, 3, 0), e::jal(0, 0x2000 - 0x10)});
  h.steps(2);  // RW data: allowed
  EXPECT_EQ(h.core.pc(), 8u);
  h.steps(1);  // a store into the code
  EXPECT_EQ(h.csr(kCsrMcause), kStoreAccessFault);
  EXPECT_EQ(h.csr(kCsrMtval), 0x40u);
  ASSERT_TRUE(h.core.last_denial());
  EXPECT_EQ(h.core.last_denial()->access, 'w');
  EXPECT_EQ(h.word(0x40), 0u) << "the store did not happen";
  h.core.set_pc(0xC);
  h.steps(1);  // a load from the guard
  EXPECT_EQ(h.csr(kCsrMcause), kLoadAccessFault);
  EXPECT_EQ(h.csr(kCsrMtval), 0x3010u);
  EXPECT_EQ(h.core.last_denial()->access, 'r');
  h.core.set_pc(0x10);
  h.steps(2);  // jump into data, which does not execute
  EXPECT_EQ(h.csr(kCsrMcause), kFetchAccessFault);
  EXPECT_EQ(h.csr(kCsrMepc), 0x2000u);
  EXPECT_EQ(h.core.last_denial()->access, 'x');
  h.core.set_ram_permissions({});
  h.core.set_pc(0x2000);  // (0x2000 holds the word stored above: 0 - illegal, but fetched)
  h.steps(1);
  EXPECT_EQ(h.csr(kCsrMcause), kIllegalInstruction) << "no protection: the data executes";
}

TEST(Rv32Watch, ALoadOrStoreOnAWatchedRangeStopsBeforeTheAccess) {
  Hart h;
  h.core.set_reg(2, 0x2000);
  h.core.set_reg(1, 0x55);
  h.put(0, {e::lw(4, 2, 0), e::sw(1, 2, 4), e::sw(1, 2, 8), e::addi(6, 0, 1), e::kWfi});
  ASSERT_TRUE(h.core.add_watchpoint({0x2004, 4, false, true}));  // write
  ASSERT_TRUE(h.core.add_watchpoint({0x2000, 2, true, false}));  // read, 2 bytes of a word
  EXPECT_EQ(h.core.run(1000), Core::Stop::watchpoint);
  EXPECT_EQ(h.core.pc(), 0u) << "stopped before the load";
  EXPECT_EQ(h.core.instructions(), 0u);
  EXPECT_EQ(h.core.watch_hit()->addr, 0x2000u);
  EXPECT_FALSE(h.core.watch_hit()->write);
  h.core.resume_over_watchpoint();
  EXPECT_EQ(h.core.run(1000), Core::Stop::watchpoint);
  EXPECT_EQ(h.core.pc(), 4u) << "the load went, the store stopped";
  EXPECT_TRUE(h.core.watch_hit()->write);
  EXPECT_EQ(h.word(0x2004), 0u);
  h.core.resume_over_watchpoint();
  EXPECT_EQ(h.core.run(1000), Core::Stop::wfi) << "0x2008 is not watched";
  EXPECT_EQ(h.word(0x2004), 0x55u);
  EXPECT_TRUE(h.core.remove_watchpoint({0x2004, 4, false, true}));
  EXPECT_FALSE(h.core.remove_watchpoint({0x2004, 4, false, true}));
  for (std::size_t i = 1; i < Core::kMaxWatchpoints; ++i) EXPECT_TRUE(h.core.add_watchpoint({0x100, 4, true, true}));
  EXPECT_FALSE(h.core.add_watchpoint({0x100, 4, true, true})) << "at most kMaxWatchpoints";
}

TEST(Rv32Debug, StopOnExceptionHoldsTheFaultUntilDeliveredOrDiscarded) {
  TrapHart h;
  h.core.set_stop_on_exception(true);
  h.core.set_reg(2, 0x20000000);  // unmapped
  h.put(0, {e::addi(1, 0, 7), e::sw(1, 2, 0), e::addi(3, 0, 1)});
  EXPECT_EQ(h.core.run(1000), Core::Stop::exception);
  EXPECT_EQ(h.core.pc(), 4u) << "at the faulting store, its trap not taken";
  EXPECT_EQ(h.csr(kCsrMcause), 0u);
  EXPECT_EQ(h.core.pending_exception()->cause, kStoreAccessFault);
  EXPECT_EQ(h.core.pending_exception()->tval, 0x20000000u);
  EXPECT_EQ(h.core.run(1000), Core::Stop::exception) << "not delivered: the store runs again and faults again";
  h.core.deliver_exception();
  EXPECT_EQ(h.core.pc(), kHandler);
  EXPECT_EQ(h.csr(kCsrMcause), kStoreAccessFault);
  EXPECT_EQ(h.csr(kCsrMepc), 4u);
  EXPECT_EQ(h.core.traps_taken(), 1u);
}

TEST(Rv32Retire, TheHookSeesEveryRetiredInstructionAndNoTrap) {
  TrapHart h;
  std::vector<std::uint32_t> pcs;
  h.core.on_retire = [&](std::uint32_t pc, const Core::Decoded&) { pcs.push_back(pc); };
  h.put(0, {e::addi(1, 0, 1), e::kEcall, e::addi(2, 0, 2)});
  h.put(kHandler, {e::kMret});
  h.core.write_csr(kCsrMepc, 8);
  h.steps(4);  // addi, ecall (a trap: not retired), the handler's mret, then... the mret returns to 4 (ecall again)
  ASSERT_GE(pcs.size(), 2u);
  EXPECT_EQ(pcs[0], 0u);
  EXPECT_EQ(pcs[1], kHandler) << "the ecall did not retire";
  EXPECT_EQ(pcs.size(), h.core.instructions());
}
