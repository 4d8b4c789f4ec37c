#include "rv32_cpu/rv32_disasm.h"

#include <cstdarg>
#include <algorithm>
#include <cstdio>

#include "rv32_cpu/rv32_ops.h"

namespace lensvp::rv32 {

namespace {
const char* const kNames[] = {
    "?",     "illegal", "lui",   "auipc", "jal",   "jalr",   "beq",    "bne",   "blt",   "bge",    "bltu",  "bgeu",
    "lb",    "lh",      "lw",    "lbu",   "lhu",   "sb",     "sh",     "sw",    "addi",  "slti",   "sltiu", "xori",
    "ori",   "andi",    "slli",  "srli",  "srai",  "add",    "sub",    "sll",   "slt",   "sltu",   "xor",   "srl",
    "sra",   "or",      "and",   "mul",   "mulh",  "mulhsu", "mulhu",  "div",   "divu",  "rem",    "remu",  "fence",
    "ecall", "ebreak",  "mret",  "wfi",   "csrrw", "csrrs",  "csrrc",  "csrrwi", "csrrsi", "csrrci", "(fetch denied)"};
static_assert(sizeof kNames / sizeof kNames[0] == kFetchDenied + 1, "a name for every operation");

// The disassembly goes into the caller's buffer (the instruction trace formats millions).
struct Out {
  char* buf;
  std::size_t size;
};
std::size_t format(Out o, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
std::size_t format(Out o, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(o.buf, o.size, fmt, ap);
  va_end(ap);
  return n < 0 ? 0 : std::min<std::size_t>(std::size_t(n), o.size - 1);
}
}  // namespace

const char* abi_name(unsigned reg) {
  static const char* const names[32] = {"zero", "ra", "sp", "gp", "tp",  "t0",  "t1", "t2", "s0", "s1", "a0",
                                        "a1",   "a2", "a3", "a4", "a5",  "a6",  "a7", "s2", "s3", "s4", "s5",
                                        "s6",   "s7", "s8", "s9", "s10", "s11", "t3", "t4", "t5", "t6"};
  return names[reg & 31];
}

unsigned written_register(const Core::Decoded& d) {
  switch (d.op) {
    case kNone: case kIllegal: case kBeq: case kBne: case kBlt: case kBge: case kBltu: case kBgeu:
    case kSb: case kSh: case kSw: case kFence: case kEcall: case kEbreak: case kMret: case kWfi: case kFetchDenied:
      return 0;
    default: return d.rd;
  }
}

std::string disassemble(const Core::Decoded& d, std::uint32_t pc) {
  char buf[96];
  disassemble(d, pc, buf, sizeof buf);
  return buf;
}

std::size_t disassemble(const Core::Decoded& d, std::uint32_t pc, char* buf, std::size_t size) {
  const Out o{buf, size};
  const char* n = d.op <= kFetchDenied ? kNames[d.op] : "?";
  const char *rd = abi_name(d.rd), *rs1 = abi_name(d.rs1), *rs2 = abi_name(d.rs2);
  switch (d.op) {
    case kLui: case kAuipc: return format(o, "%s %s, 0x%x", n, rd, static_cast<std::uint32_t>(d.imm) >> 12);
    case kJal: return format(o, "%s %s, 0x%08x", n, rd, pc + static_cast<std::uint32_t>(d.imm));
    case kJalr: case kLb: case kLh: case kLw: case kLbu: case kLhu: return format(o, "%s %s, %d(%s)", n, rd, d.imm, rs1);
    case kBeq: case kBne: case kBlt: case kBge: case kBltu: case kBgeu:
      return format(o, "%s %s, %s, 0x%08x", n, rs1, rs2, pc + static_cast<std::uint32_t>(d.imm));
    case kSb: case kSh: case kSw: return format(o, "%s %s, %d(%s)", n, rs2, d.imm, rs1);
    case kAddi: case kSlti: case kSltiu: case kXori: case kOri: case kAndi: return format(o, "%s %s, %s, %d", n, rd, rs1, d.imm);
    case kSlli: case kSrli: case kSrai: return format(o, "%s %s, %s, 0x%x", n, rd, rs1, unsigned(d.imm));  // (as objdump)
    case kCsrrw: case kCsrrs: case kCsrrc: return format(o, "%s %s, 0x%03x, %s", n, rd, static_cast<unsigned>(d.imm), rs1);
    case kCsrrwi: case kCsrrsi: case kCsrrci: return format(o, "%s %s, 0x%03x, %u", n, rd, static_cast<unsigned>(d.imm), d.rs1);
    case kFence: case kEcall: case kEbreak: case kMret: case kWfi: case kIllegal: case kFetchDenied: case kNone:
      return format(o, "%s", n);
    default: return format(o, "%s %s, %s, %s", n, rd, rs1, rs2);  // register-register (I, M)
  }
}

}  // namespace lensvp::rv32
