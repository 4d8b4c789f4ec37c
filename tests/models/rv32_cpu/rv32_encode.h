// Instruction encoders for the rv32 tests (base formats of the unprivileged spec, ch. 2).
#pragma once

#include <cstdint>

namespace lensvp::rv32::enc {

constexpr std::uint32_t r(std::uint32_t f7, unsigned rs2, unsigned rs1, std::uint32_t f3, unsigned rd, std::uint32_t op) {
  return f7 << 25 | rs2 << 20 | rs1 << 15 | f3 << 12 | rd << 7 | op;
}
constexpr std::uint32_t i(std::int32_t imm, unsigned rs1, std::uint32_t f3, unsigned rd, std::uint32_t op) {
  return (static_cast<std::uint32_t>(imm) & 0xFFF) << 20 | rs1 << 15 | f3 << 12 | rd << 7 | op;
}
constexpr std::uint32_t s(std::int32_t imm, unsigned rs2, unsigned rs1, std::uint32_t f3, std::uint32_t op = 0x23) {
  const auto u = static_cast<std::uint32_t>(imm);
  return ((u >> 5) & 0x7F) << 25 | rs2 << 20 | rs1 << 15 | f3 << 12 | (u & 0x1F) << 7 | op;
}
constexpr std::uint32_t b(std::int32_t off, unsigned rs2, unsigned rs1, std::uint32_t f3) {
  const auto u = static_cast<std::uint32_t>(off);
  return ((u >> 12) & 1) << 31 | ((u >> 5) & 0x3F) << 25 | rs2 << 20 | rs1 << 15 | f3 << 12 | ((u >> 1) & 0xF) << 8 |
         ((u >> 11) & 1) << 7 | 0x63;
}
constexpr std::uint32_t u(std::uint32_t imm20, unsigned rd, std::uint32_t op) { return imm20 << 12 | rd << 7 | op; }
constexpr std::uint32_t j(std::int32_t off, unsigned rd) {
  const auto v = static_cast<std::uint32_t>(off);
  return ((v >> 20) & 1) << 31 | ((v >> 1) & 0x3FF) << 21 | ((v >> 11) & 1) << 20 | ((v >> 12) & 0xFF) << 12 | rd << 7 |
         0x6F;
}

constexpr std::uint32_t addi(unsigned rd, unsigned rs1, std::int32_t imm) { return i(imm, rs1, 0, rd, 0x13); }
constexpr std::uint32_t add(unsigned rd, unsigned rs1, unsigned rs2) { return r(0, rs2, rs1, 0, rd, 0x33); }
constexpr std::uint32_t lw(unsigned rd, unsigned rs1, std::int32_t imm) { return i(imm, rs1, 2, rd, 0x03); }
constexpr std::uint32_t sw(unsigned rs2, unsigned rs1, std::int32_t imm) { return s(imm, rs2, rs1, 2); }
constexpr std::uint32_t lui(unsigned rd, std::uint32_t imm20) { return u(imm20, rd, 0x37); }
constexpr std::uint32_t bne(unsigned rs1, unsigned rs2, std::int32_t off) { return b(off, rs2, rs1, 1); }
constexpr std::uint32_t jal(unsigned rd, std::int32_t off) { return j(off, rd); }
constexpr std::uint32_t csr(std::uint32_t f3, unsigned rd, std::uint32_t csr_no, unsigned rs1) {
  return csr_no << 20 | rs1 << 15 | f3 << 12 | rd << 7 | 0x73;
}
constexpr std::uint32_t csrrw(unsigned rd, std::uint32_t c, unsigned rs1) { return csr(1, rd, c, rs1); }
constexpr std::uint32_t csrrs(unsigned rd, std::uint32_t c, unsigned rs1) { return csr(2, rd, c, rs1); }
constexpr std::uint32_t csrrc(unsigned rd, std::uint32_t c, unsigned rs1) { return csr(3, rd, c, rs1); }
constexpr std::uint32_t csrrwi(unsigned rd, std::uint32_t c, unsigned z) { return csr(5, rd, c, z); }
constexpr std::uint32_t csrrsi(unsigned rd, std::uint32_t c, unsigned z) { return csr(6, rd, c, z); }
constexpr std::uint32_t csrrci(unsigned rd, std::uint32_t c, unsigned z) { return csr(7, rd, c, z); }
constexpr std::uint32_t kEcall = 0x00000073, kEbreak = 0x00100073, kMret = 0x30200073, kWfi = 0x10500073;

}  // namespace lensvp::rv32::enc
