// The decoder's operations (Core::Decoded::op): the core's and the disassembler's, not an
// interface of the core.  RV32C instructions decode to their base operations.
#pragma once

#include <cstdint>

namespace lensvp::rv32 {

enum Op : std::uint8_t {
  kNone = 0, kIllegal,
  kLui, kAuipc, kJal, kJalr,
  kBeq, kBne, kBlt, kBge, kBltu, kBgeu,
  kLb, kLh, kLw, kLbu, kLhu, kSb, kSh, kSw,
  kAddi, kSlti, kSltiu, kXori, kOri, kAndi, kSlli, kSrli, kSrai,
  kAdd, kSub, kSll, kSlt, kSltu, kXor, kSrl, kSra, kOr, kAnd,
  kMul, kMulh, kMulhsu, kMulhu, kDiv, kDivu, kRem, kRemu,
  kFence, kEcall, kEbreak, kMret, kWfi,
  kCsrrw, kCsrrs, kCsrrc, kCsrrwi, kCsrrsi, kCsrrci,
  kFetchDenied,  // a halfword memory protection does not let execute: instruction access fault
};

}  // namespace lensvp::rv32
