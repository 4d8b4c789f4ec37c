#include "rv32_cpu/rv32_core.h"
#include "rv32_cpu/rv32_ops.h"

#include <algorithm>
#include <cstring>

namespace lensvp::rv32 {

namespace {

constexpr std::uint32_t bits(std::uint32_t v, unsigned hi, unsigned lo) { return (v >> lo) & ((1u << (hi - lo + 1)) - 1u); }
constexpr std::int32_t sext(std::uint32_t v, unsigned width) {
  return static_cast<std::int32_t>(v << (32 - width)) >> (32 - width);
}

Core::Decoded make(std::uint8_t op, unsigned rd, unsigned rs1, unsigned rs2, std::int32_t imm, unsigned len,
                   std::uint32_t raw) {
  Core::Decoded d;
  d.op = op;
  d.rd = static_cast<std::uint8_t>(rd);
  d.rs1 = static_cast<std::uint8_t>(rs1);
  d.rs2 = static_cast<std::uint8_t>(rs2);
  d.imm = imm;
  d.len = static_cast<std::uint8_t>(len);
  d.raw = raw;
  return d;
}

Core::Decoded illegal(std::uint32_t raw, unsigned len) { return make(kIllegal, 0, 0, 0, 0, len, raw); }

Core::Decoded decode32(std::uint32_t in) {
  const unsigned rd = bits(in, 11, 7), rs1 = bits(in, 19, 15), rs2 = bits(in, 24, 20);
  const unsigned f3 = bits(in, 14, 12), f7 = bits(in, 31, 25);
  const std::int32_t imm_i = static_cast<std::int32_t>(in) >> 20;
  const std::int32_t imm_s = sext((bits(in, 31, 25) << 5) | bits(in, 11, 7), 12);
  const std::int32_t imm_b =
      sext((bits(in, 31, 31) << 12) | (bits(in, 7, 7) << 11) | (bits(in, 30, 25) << 5) | (bits(in, 11, 8) << 1), 13);
  const std::int32_t imm_u = static_cast<std::int32_t>(in & 0xFFFFF000u);
  const std::int32_t imm_j =
      sext((bits(in, 31, 31) << 20) | (bits(in, 19, 12) << 12) | (bits(in, 20, 20) << 11) | (bits(in, 30, 21) << 1), 21);
  auto r = [&](std::uint8_t op) { return make(op, rd, rs1, rs2, 0, 4, in); };
  auto i = [&](std::uint8_t op, std::int32_t imm) { return make(op, rd, rs1, 0, imm, 4, in); };
  switch (in & 0x7F) {
    case 0x37: return make(kLui, rd, 0, 0, imm_u, 4, in);
    case 0x17: return make(kAuipc, rd, 0, 0, imm_u, 4, in);
    case 0x6F: return make(kJal, rd, 0, 0, imm_j, 4, in);
    case 0x67: return f3 == 0 ? i(kJalr, imm_i) : illegal(in, 4);
    case 0x63: {
      static constexpr std::uint8_t ops[8] = {kBeq, kBne, kIllegal, kIllegal, kBlt, kBge, kBltu, kBgeu};
      return ops[f3] == kIllegal ? illegal(in, 4) : make(ops[f3], 0, rs1, rs2, imm_b, 4, in);
    }
    case 0x03: {
      static constexpr std::uint8_t ops[8] = {kLb, kLh, kLw, kIllegal, kLbu, kLhu, kIllegal, kIllegal};
      return ops[f3] == kIllegal ? illegal(in, 4) : i(ops[f3], imm_i);
    }
    case 0x23: {
      static constexpr std::uint8_t ops[8] = {kSb, kSh, kSw, kIllegal, kIllegal, kIllegal, kIllegal, kIllegal};
      return ops[f3] == kIllegal ? illegal(in, 4) : make(ops[f3], 0, rs1, rs2, imm_s, 4, in);
    }
    case 0x13:
      switch (f3) {
        case 0: return i(kAddi, imm_i);
        case 2: return i(kSlti, imm_i);
        case 3: return i(kSltiu, imm_i);
        case 4: return i(kXori, imm_i);
        case 6: return i(kOri, imm_i);
        case 7: return i(kAndi, imm_i);
        case 1: return f7 == 0 ? i(kSlli, static_cast<std::int32_t>(rs2)) : illegal(in, 4);
        default: return f7 == 0 ? i(kSrli, static_cast<std::int32_t>(rs2))
                        : f7 == 0x20 ? i(kSrai, static_cast<std::int32_t>(rs2)) : illegal(in, 4);
      }
    case 0x33:
      if (f7 == 0) {
        static constexpr std::uint8_t ops[8] = {kAdd, kSll, kSlt, kSltu, kXor, kSrl, kOr, kAnd};
        return r(ops[f3]);
      }
      if (f7 == 1) {
        static constexpr std::uint8_t ops[8] = {kMul, kMulh, kMulhsu, kMulhu, kDiv, kDivu, kRem, kRemu};
        return r(ops[f3]);
      }
      if (f7 == 0x20 && f3 == 0) return r(kSub);
      if (f7 == 0x20 && f3 == 5) return r(kSra);
      return illegal(in, 4);
    case 0x0F:
      return f3 == 0 ? make(kFence, 0, 0, 0, 0, 4, in) : illegal(in, 4);  // fence.i: Zifencei is not in the core
    case 0x73:
      switch (f3) {
        case 0:
          if (in == 0x00000073u) return make(kEcall, 0, 0, 0, 0, 4, in);
          if (in == 0x00100073u) return make(kEbreak, 0, 0, 0, 0, 4, in);
          if (in == 0x30200073u) return make(kMret, 0, 0, 0, 0, 4, in);
          if (in == 0x10500073u) return make(kWfi, 0, 0, 0, 0, 4, in);
          return illegal(in, 4);
        case 1: return i(kCsrrw, imm_i & 0xFFF);
        case 2: return i(kCsrrs, imm_i & 0xFFF);
        case 3: return i(kCsrrc, imm_i & 0xFFF);
        case 5: return i(kCsrrwi, imm_i & 0xFFF);
        case 6: return i(kCsrrsi, imm_i & 0xFFF);
        case 7: return i(kCsrrci, imm_i & 0xFFF);
        default: return illegal(in, 4);
      }
    default:
      return illegal(in, 4);
  }
}

// RV32C, expanded to the base operations (the C extension's table 16.5-16.7).
Core::Decoded decode16(std::uint32_t in) {
  const unsigned f3 = bits(in, 15, 13);
  const unsigned rd = bits(in, 11, 7), rs2 = bits(in, 6, 2);
  const unsigned rdp = 8 + bits(in, 4, 2), rs1p = 8 + bits(in, 9, 7);
  const std::int32_t imm6 = sext((bits(in, 12, 12) << 5) | bits(in, 6, 2), 6);
  auto c = [&](std::uint8_t op, unsigned d, unsigned s1, unsigned s2, std::int32_t imm) {
    return make(op, d, s1, s2, imm, 2, in);
  };
  switch (in & 3) {
    case 0:
      switch (f3) {
        case 0: {  // c.addi4spn
          const std::uint32_t imm =
              (bits(in, 12, 11) << 4) | (bits(in, 10, 7) << 6) | (bits(in, 6, 6) << 2) | (bits(in, 5, 5) << 3);
          return imm ? c(kAddi, rdp, 2, 0, static_cast<std::int32_t>(imm)) : illegal(in, 2);
        }
        case 2:
        case 6: {  // c.lw, c.sw
          const std::int32_t imm =
              static_cast<std::int32_t>((bits(in, 12, 10) << 3) | (bits(in, 6, 6) << 2) | (bits(in, 5, 5) << 6));
          return f3 == 2 ? c(kLw, rdp, rs1p, 0, imm) : c(kSw, 0, rs1p, rdp, imm);
        }
        default: return illegal(in, 2);  // floating-point loads/stores, reserved
      }
    case 1:
      switch (f3) {
        case 0: return c(kAddi, rd, rd, 0, imm6);  // c.addi (c.nop)
        case 1:
        case 5: {  // c.jal, c.j
          const std::int32_t imm = sext((bits(in, 12, 12) << 11) | (bits(in, 11, 11) << 4) | (bits(in, 10, 9) << 8) |
                                            (bits(in, 8, 8) << 10) | (bits(in, 7, 7) << 6) | (bits(in, 6, 6) << 7) |
                                            (bits(in, 5, 3) << 1) | (bits(in, 2, 2) << 5),
                                        12);
          return c(kJal, f3 == 1 ? 1 : 0, 0, 0, imm);
        }
        case 2: return c(kAddi, rd, 0, 0, imm6);  // c.li
        case 3:
          if (rd == 2) {  // c.addi16sp
            const std::int32_t imm = sext((bits(in, 12, 12) << 9) | (bits(in, 6, 6) << 4) | (bits(in, 5, 5) << 6) |
                                              (bits(in, 4, 3) << 7) | (bits(in, 2, 2) << 5),
                                          10);
            return imm ? c(kAddi, 2, 2, 0, imm) : illegal(in, 2);
          }
          return imm6 ? c(kLui, rd, 0, 0, imm6 * 4096) : illegal(in, 2);  // c.lui
        case 4:
          switch (bits(in, 11, 10)) {
            case 0: return bits(in, 12, 12) ? illegal(in, 2) : c(kSrli, rs1p, rs1p, 0, static_cast<std::int32_t>(rs2));
            case 1: return bits(in, 12, 12) ? illegal(in, 2) : c(kSrai, rs1p, rs1p, 0, static_cast<std::int32_t>(rs2));
            case 2: return c(kAndi, rs1p, rs1p, 0, imm6);
            default: {
              if (bits(in, 12, 12)) return illegal(in, 2);  // subw/addw: RV64
              static constexpr std::uint8_t ops[4] = {kSub, kXor, kOr, kAnd};
              return c(ops[bits(in, 6, 5)], rs1p, rs1p, rdp, 0);
            }
          }
        default: {  // 6, 7: c.beqz, c.bnez
          const std::int32_t imm = sext((bits(in, 12, 12) << 8) | (bits(in, 11, 10) << 3) | (bits(in, 6, 5) << 6) |
                                            (bits(in, 4, 3) << 1) | (bits(in, 2, 2) << 5),
                                        9);
          return c(f3 == 6 ? kBeq : kBne, 0, rs1p, 0, imm);
        }
      }
    default:  // 2
      switch (f3) {
        case 0: return bits(in, 12, 12) ? illegal(in, 2) : c(kSlli, rd, rd, 0, static_cast<std::int32_t>(rs2));
        case 2: {  // c.lwsp
          const std::int32_t imm =
              static_cast<std::int32_t>((bits(in, 12, 12) << 5) | (bits(in, 6, 4) << 2) | (bits(in, 3, 2) << 6));
          return rd ? c(kLw, rd, 2, 0, imm) : illegal(in, 2);
        }
        case 4:
          if (!bits(in, 12, 12)) {
            if (rs2 == 0) return rd ? c(kJalr, 0, rd, 0, 0) : illegal(in, 2);  // c.jr
            return c(kAdd, rd, 0, rs2, 0);                                     // c.mv
          }
          if (rs2 == 0) return rd ? c(kJalr, 1, rd, 0, 0) : c(kEbreak, 0, 0, 0, 0);  // c.jalr, c.ebreak
          return c(kAdd, rd, rd, rs2, 0);                                             // c.add
        case 6: {  // c.swsp
          const std::int32_t imm = static_cast<std::int32_t>((bits(in, 12, 9) << 2) | (bits(in, 8, 7) << 6));
          return c(kSw, 0, 2, rs2, imm);
        }
        default: return illegal(in, 2);  // floating point
      }
  }
}

}  // namespace

Core::Decoded Core::decode(std::uint32_t insn) {
  if ((insn & 3) != 3) return decode16(insn & 0xFFFF);
  if ((insn & 0x1C) == 0x1C) return illegal(insn, 4);  // 48-bit and longer encodings
  return decode32(insn);
}

bool Core::is_illegal(const Decoded& d) { return d.op == kIllegal; }

Core::Core(Bus& bus, CycleTable timing) : bus_(bus), t_(timing) {}

void Core::set_ram(std::uint8_t* data, std::uint32_t base, std::uint32_t size) {
  ram_ = data;
  ram_base_ = base;
  ram_size_ = data ? size : 0;
  decoded_.assign(ram_size_ / 2 + 1, Decoded{});
  pad_permissions();
}

void Core::reset(std::uint32_t pc) {
  std::fill(std::begin(x_), std::end(x_), 0u);
  pc_ = pc;
  mstatus_ = kMstatusMpp;
  misa_ = kMisaRv32imc;
  mie_ = mip_ = mtvec_ = mscratch_ = mepc_ = mcause_ = mtval_ = 0;
  cycles_ = instret_ = traps_ = 0;
  cycle_offset_ = instret_offset_ = 0;
  std::fill(std::begin(irq_count_), std::end(irq_count_), 0u);
  update_irq_armed();
  invalidate_decoded();
}

void Core::invalidate_decoded() { std::fill(decoded_.begin(), decoded_.end(), Decoded{}); }

void Core::invalidate_at(std::uint32_t off, unsigned size) {
  // A 4-byte instruction may start one halfword before the bytes written.
  const std::uint32_t first = off >> 1, last = (off + size - 1) >> 1;
  if (first > 0) decoded_[first - 1].op = kNone;
  for (std::uint32_t h = first; h <= last; ++h) decoded_[h].op = kNone;
}

void Core::add_breakpoint(std::uint32_t pc) {
  if (std::find(breakpoints_.begin(), breakpoints_.end(), pc) == breakpoints_.end()) breakpoints_.push_back(pc);
}

void Core::remove_breakpoint(std::uint32_t pc) {
  breakpoints_.erase(std::remove(breakpoints_.begin(), breakpoints_.end(), pc), breakpoints_.end());
}

void Core::set_pending(std::uint32_t bit, bool level) {
  mip_ = level ? (mip_ | bit) : (mip_ & ~bit);
  update_irq_armed();
}

void Core::update_irq_armed() { irq_armed_ = interrupt_enabled_pending(); }

void Core::take_trap(std::uint32_t cause, std::uint32_t tval) {
  if (stop_on_exception_ && !delivering_ && !(cause & kInterruptBit)) {
    pending_exception_ = PendingException{cause, tval};  // the debugger decides (deliver or discard)
    halt();
    return;
  }
  mepc_ = pc_;
  mcause_ = cause;
  mtval_ = tval;
  mstatus_ = (mstatus_ & ~(kMstatusMie | kMstatusMpie)) | ((mstatus_ & kMstatusMie) ? kMstatusMpie : 0u);
  const std::uint32_t base = mtvec_ & ~3u;
  pc_ = ((mtvec_ & 1) && (cause & kInterruptBit)) ? base + 4 * (cause & 0x1F) : base;
  cycles_ += t_.trap;
  ++traps_;
  last_cause_ = cause;
  last_trap_cycle_ = cycles_;
  update_irq_armed();
  if (on_trap) on_trap(cause, cycles_);
}

void Core::deliver_exception() {
  if (!pending_exception_) return;
  const PendingException p = *pending_exception_;
  pending_exception_.reset();
  delivering_ = true;
  take_trap(p.cause, p.tval);
  delivering_ = false;
}

bool Core::add_watchpoint(const Watchpoint& w) {
  if (watchpoints_.size() >= kMaxWatchpoints) return false;
  watchpoints_.push_back(w);
  mem_checks_ = true;
  return true;
}

bool Core::remove_watchpoint(const Watchpoint& w) {
  const auto it = std::find_if(watchpoints_.begin(), watchpoints_.end(), [&](const Watchpoint& v) {
    return v.addr == w.addr && v.len == w.len && v.on_read == w.on_read && v.on_write == w.on_write;
  });
  if (it == watchpoints_.end()) return false;
  watchpoints_.erase(it);
  mem_checks_ = !watchpoints_.empty() || !perms_.empty();
  return true;
}

void Core::clear_watchpoints() {
  watchpoints_.clear();
  mem_checks_ = !perms_.empty();
}

void Core::resume_over_watchpoint() {
  skip_watch_instret_ = instret_;
  skip_watch_pc_ = pc_;
}

void Core::set_ram_permissions(std::vector<std::uint8_t> granules) {
  perms_ = std::move(granules);
  pad_permissions();
  mem_checks_ = !watchpoints_.empty() || !perms_.empty();
  invalidate_decoded();  // fetch permission is decided when a halfword is decoded
}

// A table shorter than the RAM (or set before it): the rest is data, read/write, not executable.
void Core::pad_permissions() {
  if (!perms_.empty() && perms_.size() < (ram_size_ + 3) / 4) perms_.resize((ram_size_ + 3) / 4, kPermR | kPermW);
}

bool Core::checked_access(std::uint32_t addr, unsigned size, bool write) {
  if (!watchpoints_.empty() && !(instret_ == skip_watch_instret_ && pc_ == skip_watch_pc_)) {
    for (const Watchpoint& w : watchpoints_)
      if ((write ? w.on_write : w.on_read) && std::uint64_t(addr) < std::uint64_t(w.addr) + w.len &&
          std::uint64_t(w.addr) < std::uint64_t(addr) + size) {
        watch_hit_ = WatchHit{w, addr, write};
        halt();
        return false;
      }
  }
  const std::uint32_t off = addr - ram_base_;
  if (!perms_.empty() && off < ram_size_ && !(perms_[off >> 2] & (write ? kPermW : kPermR))) {
    last_denial_ = Denial{addr, write ? 'w' : 'r'};
    take_trap(write ? kStoreAccessFault : kLoadAccessFault, addr);
    return false;
  }
  return true;
}

// Priority MEI, MSI, MTI (privileged spec 3.1.9).
bool Core::take_interrupt() {
  const std::uint32_t p = mip_ & mie_;
  if (!(mstatus_ & kMstatusMie) || !p) return false;
  const std::uint32_t code = (p & kMeip) ? kMachineExternal : (p & kMsip) ? kMachineSoftware : kMachineTimer;
  ++irq_count_[code];
  take_trap(kInterruptBit | code, 0);
  return true;
}

bool Core::jump_to(std::uint32_t target) {
  if (!(misa_ & (1u << ('C' - 'A'))) && (target & 2)) {
    take_trap(kFetchMisaligned, target);
    return false;
  }
  next_pc_ = target;
  return true;
}

bool Core::load(std::uint32_t addr, unsigned size, bool sign, std::uint32_t& value) {
  if (addr & (size - 1)) {
    take_trap(kLoadMisaligned, addr);
    return false;
  }
  if (mem_checks_ && !checked_access(addr, size, false)) return false;
  std::uint32_t raw = 0;
  const std::uint32_t off = addr - ram_base_;
  if (off < ram_size_ && size <= ram_size_ - off) {
    std::memcpy(&raw, ram_ + off, size);  // little-endian host (the wrapper checks)
    cycles_ += t_.load;
  } else {
    std::uint64_t c = cycles_ + t_.load;
    const bool ok = bus_.load(addr, size, raw, c);
    cycles_ = c;
    if (!ok) {
      take_trap(kLoadAccessFault, addr);
      return false;
    }
  }
  if (size < 4) raw = sign ? static_cast<std::uint32_t>(sext(raw, 8 * size)) : raw & ((1u << (8 * size)) - 1u);
  value = raw;
  return true;
}

bool Core::store(std::uint32_t addr, unsigned size, std::uint32_t value) {
  if (addr & (size - 1)) {
    take_trap(kStoreMisaligned, addr);
    return false;
  }
  if (mem_checks_ && !checked_access(addr, size, true)) return false;
  const std::uint32_t off = addr - ram_base_;
  if (off < ram_size_ && size <= ram_size_ - off) {
    std::memcpy(ram_ + off, &value, size);
    invalidate_at(off, size);
    cycles_ += t_.store;
    return true;
  }
  std::uint64_t c = cycles_ + t_.store;
  const bool ok = bus_.store(addr, size, size == 4 ? value : value & ((1u << (8 * size)) - 1u), c);
  cycles_ = c;
  if (!ok) {
    take_trap(kStoreAccessFault, addr);
    return false;
  }
  return true;
}

bool Core::read_csr(std::uint32_t csr, std::uint32_t& v) const {
  const std::uint64_t cyc = cycles_ + cycle_offset_, ins = instret_ + instret_offset_;
  switch (csr) {
    case kCsrMstatus: v = mstatus_ | kMstatusMpp; return true;
    case kCsrMisa: v = misa_; return true;
    case kCsrMie: v = mie_; return true;
    case kCsrMip: v = mip_; return true;
    case kCsrMtvec: v = mtvec_; return true;
    case kCsrMscratch: v = mscratch_; return true;
    case kCsrMepc: v = (misa_ & (1u << ('C' - 'A'))) ? mepc_ : mepc_ & ~3u; return true;
    case kCsrMcause: v = mcause_; return true;
    case kCsrMtval: v = mtval_; return true;
    case kCsrMcycle: case kCsrCycle: v = static_cast<std::uint32_t>(cyc); return true;
    case kCsrMcycleh: case kCsrCycleh: v = static_cast<std::uint32_t>(cyc >> 32); return true;
    case kCsrMinstret: case kCsrInstret: v = static_cast<std::uint32_t>(ins); return true;
    case kCsrMinstreth: case kCsrInstreth: v = static_cast<std::uint32_t>(ins >> 32); return true;
    case kCsrMvendorid: case kCsrMarchid: case kCsrMimpid: case kCsrMhartid: v = 0; return true;
    default: return false;
  }
}

bool Core::write_csr(std::uint32_t csr, std::uint32_t v) {
  const std::uint64_t cyc = cycles_ + cycle_offset_, ins = instret_ + instret_offset_;
  switch (csr) {
    case kCsrMstatus: mstatus_ = (v & (kMstatusMie | kMstatusMpie)) | kMstatusMpp; break;
    case kCsrMisa: {
      // Only C is writable; it cannot be cleared while the next instruction is not 4-aligned.
      const bool c = v & (1u << ('C' - 'A'));
      if (!c && (next_pc_ & 2)) break;
      if (c != bool(misa_ & (1u << ('C' - 'A')))) invalidate_decoded();
      misa_ = c ? kMisaRv32imc : kMisaRv32imc & ~(1u << ('C' - 'A'));
      break;
    }
    case kCsrMie: mie_ = v & (kMsip | kMtip | kMeip); break;
    case kCsrMip: break;  // MEIP, MTIP, MSIP follow their lines
    case kCsrMtvec: mtvec_ = v & ~2u; break;  // modes 0 (direct) and 1 (vectored)
    case kCsrMscratch: mscratch_ = v; break;
    case kCsrMepc: mepc_ = v & ~1u; break;
    case kCsrMcause: mcause_ = v; break;
    case kCsrMtval: mtval_ = v; break;
    case kCsrMcycle: cycle_offset_ = ((cyc & ~0xFFFFFFFFull) | v) - cycles_; break;
    case kCsrMcycleh: cycle_offset_ = ((std::uint64_t(v) << 32) | (cyc & 0xFFFFFFFFull)) - cycles_; break;
    // minstret counts this instruction after the write: the written value is seen by the next one.
    case kCsrMinstret: instret_offset_ = ((ins & ~0xFFFFFFFFull) | v) - instret_ - 1; break;
    case kCsrMinstreth: instret_offset_ = ((std::uint64_t(v) << 32) | (ins & 0xFFFFFFFFull)) - instret_ - 1; break;
    default: return false;  // unknown, or read-only (cycle, instret, ids)
  }
  update_irq_armed();
  return true;
}

bool Core::csr_op(const Decoded& d) {
  const std::uint32_t csr = static_cast<std::uint32_t>(d.imm);
  const bool imm_form = d.op >= kCsrrwi;
  const std::uint32_t src = imm_form ? d.rs1 : x_[d.rs1];
  const std::uint8_t kind = imm_form ? d.op - 3 : d.op;  // kCsrrw / kCsrrs / kCsrrc
  const bool writes = kind == kCsrrw || d.rs1 != 0;
  const bool read_only = (csr >> 10) == 3;
  std::uint32_t old = 0;
  const bool reads = kind != kCsrrw || d.rd != 0;
  if ((reads && !read_csr(csr, old)) || (writes && read_only)) {
    take_trap(kIllegalInstruction, d.raw);
    return false;
  }
  if (!reads && !read_csr(csr, old)) {  // csrrw x0: the CSR must still exist
    take_trap(kIllegalInstruction, d.raw);
    return false;
  }
  if (writes) {
    const std::uint32_t v = kind == kCsrrw ? src : kind == kCsrrs ? (old | src) : (old & ~src);
    if (!write_csr(csr, v)) {
      take_trap(kIllegalInstruction, d.raw);
      return false;
    }
  }
  x_[d.rd] = old;
  return true;
}

// Executes d at pc_; false ends the run loop (wfi).  A trap leaves pc_ at the handler.
bool Core::execute(const Decoded& d) {
  std::uint32_t* const x = x_;
  const std::uint32_t a = x[d.rs1], b = x[d.rs2];
  const std::uint32_t imm = static_cast<std::uint32_t>(d.imm);
  next_pc_ = pc_ + d.len;
  unsigned cyc = t_.alu;
  std::uint32_t v = 0;
  switch (d.op) {
    case kLui: x[d.rd] = imm; break;
    case kAuipc: x[d.rd] = pc_ + imm; break;
    case kJal:
      if (!jump_to(pc_ + imm)) return true;
      x[d.rd] = pc_ + d.len;
      cyc = t_.jump;
      break;
    case kJalr:
      if (!jump_to((a + imm) & ~1u)) return true;
      x[d.rd] = pc_ + d.len;
      cyc = t_.jump;
      break;
    case kBeq: case kBne: case kBlt: case kBge: case kBltu: case kBgeu: {
      bool taken;
      switch (d.op) {
        case kBeq: taken = a == b; break;
        case kBne: taken = a != b; break;
        case kBlt: taken = static_cast<std::int32_t>(a) < static_cast<std::int32_t>(b); break;
        case kBge: taken = static_cast<std::int32_t>(a) >= static_cast<std::int32_t>(b); break;
        case kBltu: taken = a < b; break;
        default: taken = a >= b; break;
      }
      cyc = t_.branch;
      if (taken) {
        if (!jump_to(pc_ + imm)) return true;
        cyc = t_.branch_taken;
      }
      break;
    }
    case kLb: if (!load(a + imm, 1, true, v)) return true; x[d.rd] = v; cyc = 0; break;
    case kLh: if (!load(a + imm, 2, true, v)) return true; x[d.rd] = v; cyc = 0; break;
    case kLw: if (!load(a + imm, 4, false, v)) return true; x[d.rd] = v; cyc = 0; break;
    case kLbu: if (!load(a + imm, 1, false, v)) return true; x[d.rd] = v; cyc = 0; break;
    case kLhu: if (!load(a + imm, 2, false, v)) return true; x[d.rd] = v; cyc = 0; break;
    case kSb: if (!store(a + imm, 1, b)) return true; cyc = 0; break;
    case kSh: if (!store(a + imm, 2, b)) return true; cyc = 0; break;
    case kSw: if (!store(a + imm, 4, b)) return true; cyc = 0; break;
    case kAddi: x[d.rd] = a + imm; break;
    case kSlti: x[d.rd] = static_cast<std::int32_t>(a) < d.imm; break;
    case kSltiu: x[d.rd] = a < imm; break;
    case kXori: x[d.rd] = a ^ imm; break;
    case kOri: x[d.rd] = a | imm; break;
    case kAndi: x[d.rd] = a & imm; break;
    case kSlli: x[d.rd] = a << (imm & 31); break;
    case kSrli: x[d.rd] = a >> (imm & 31); break;
    case kSrai: x[d.rd] = static_cast<std::uint32_t>(static_cast<std::int32_t>(a) >> (imm & 31)); break;
    case kAdd: x[d.rd] = a + b; break;
    case kSub: x[d.rd] = a - b; break;
    case kSll: x[d.rd] = a << (b & 31); break;
    case kSlt: x[d.rd] = static_cast<std::int32_t>(a) < static_cast<std::int32_t>(b); break;
    case kSltu: x[d.rd] = a < b; break;
    case kXor: x[d.rd] = a ^ b; break;
    case kSrl: x[d.rd] = a >> (b & 31); break;
    case kSra: x[d.rd] = static_cast<std::uint32_t>(static_cast<std::int32_t>(a) >> (b & 31)); break;
    case kOr: x[d.rd] = a | b; break;
    case kAnd: x[d.rd] = a & b; break;
    case kMul: x[d.rd] = a * b; cyc = t_.mul; break;
    case kMulh:
      x[d.rd] = static_cast<std::uint32_t>(
          (std::int64_t(static_cast<std::int32_t>(a)) * std::int64_t(static_cast<std::int32_t>(b))) >> 32);
      cyc = t_.mul;
      break;
    case kMulhsu:
      x[d.rd] = static_cast<std::uint32_t>(
          static_cast<std::uint64_t>(std::int64_t(static_cast<std::int32_t>(a)) * std::int64_t(b)) >> 32);
      cyc = t_.mul;
      break;
    case kMulhu: x[d.rd] = static_cast<std::uint32_t>((std::uint64_t(a) * b) >> 32); cyc = t_.mul; break;
    case kDiv: {
      const auto sa = static_cast<std::int32_t>(a), sb = static_cast<std::int32_t>(b);
      x[d.rd] = b == 0 ? ~0u : (sa == INT32_MIN && sb == -1) ? a : static_cast<std::uint32_t>(sa / sb);
      cyc = t_.div;
      break;
    }
    case kDivu: x[d.rd] = b == 0 ? ~0u : a / b; cyc = t_.div; break;
    case kRem: {
      const auto sa = static_cast<std::int32_t>(a), sb = static_cast<std::int32_t>(b);
      x[d.rd] = b == 0 ? a : (sa == INT32_MIN && sb == -1) ? 0u : static_cast<std::uint32_t>(sa % sb);
      cyc = t_.div;
      break;
    }
    case kRemu: x[d.rd] = b == 0 ? a : a % b; cyc = t_.div; break;
    case kFence: break;  // one hart, in-order, no caches
    case kEcall: take_trap(kEcallFromM, 0); return true;
    case kEbreak: take_trap(kBreakpoint, pc_); return true;
    case kMret:
      if (on_mret) on_mret();
      mstatus_ = (mstatus_ & ~kMstatusMie) | ((mstatus_ & kMstatusMpie) ? kMstatusMie : 0u) | kMstatusMpie;
      update_irq_armed();
      if (!jump_to(read_csr(kCsrMepc, v) ? v : 0)) return true;
      cyc = t_.mret;
      break;
    case kWfi:
      cycles_ += t_.wfi;
      ++instret_;
      pc_ = next_pc_;
      x[0] = 0;
      if (interrupt_pending()) return true;  // nothing to wait for
      stop_wfi_ = true;
      return false;
    case kCsrrw: case kCsrrs: case kCsrrc: case kCsrrwi: case kCsrrsi: case kCsrrci:
      if (!csr_op(d)) return true;
      cyc = t_.csr;
      break;
    case kFetchDenied:
      last_denial_ = Denial{pc_, 'x'};
      take_trap(kFetchAccessFault, pc_);
      return true;
    default:
      take_trap(kIllegalInstruction, d.raw);
      return true;
  }
  x[0] = 0;
  cycles_ += cyc;
  ++instret_;
  pc_ = next_pc_;
  return true;
}

Core::Stop Core::run(std::uint64_t cycle_limit) {
  limit_ = cycle_limit;
  halt_ = stop_wfi_ = false;
  watch_hit_.reset();
  pending_exception_.reset();  // resumed without deliver_exception(): discarded, the instruction runs again
  const Stop s = on_retire ? run_loop<true>() : run_loop<false>();
  skip_bp_ = false;
  return s;
}

// The instruction loop; kHooked calls on_retire after each retired instruction (a separate
// instantiation, so the loop without it has no test at all).
template <bool kHooked>
Core::Stop Core::run_loop() {
  const bool debug = !breakpoints_.empty();
  while (cycles_ < limit_) {
    if (irq_armed_ && take_interrupt()) continue;
    if (debug) {
      if (!skip_bp_ && std::find(breakpoints_.begin(), breakpoints_.end(), pc_) != breakpoints_.end())
        return Stop::breakpoint;
      skip_bp_ = false;
    }
    const std::uint32_t off = pc_ - ram_base_;
    if (off >= ram_size_) {
      take_trap(kFetchAccessFault, pc_);
      continue;
    }
    Decoded& d = decoded_[off >> 1];
    if (d.op == kNone) {
      std::uint16_t lo = 0, hi = 0;
      std::memcpy(&lo, ram_ + off, 2);
      if ((lo & 3) == 3) {
        if (ram_size_ - off < 4) {
          take_trap(kFetchAccessFault, pc_ + 2);
          continue;
        }
        std::memcpy(&hi, ram_ + off + 2, 2);
      }
      d = decode(std::uint32_t(lo) | std::uint32_t(hi) << 16);
      if (d.len == 2 && !(misa_ & (1u << ('C' - 'A')))) d = illegal(lo, 2);
      if (!perms_.empty() && !(perms_[off >> 2] & perms_[(off + d.len - 1) >> 2] & kPermX))
        d = make(kFetchDenied, 0, 0, 0, 0, d.len, d.raw);
    }
    if constexpr (kHooked) {
      const Decoded insn = d;  // (a store may overwrite the cached decode)
      const std::uint32_t pc = pc_;
      const std::uint64_t n = instret_;
      const bool go_on = execute(insn);
      if (instret_ != n) on_retire(pc, insn);
      if (!go_on) break;
    } else {
      if (!execute(d)) break;
    }
  }
  if (pending_exception_) return Stop::exception;
  if (watch_hit_) return Stop::watchpoint;
  if (halt_) return Stop::halted;
  if (stop_wfi_) return Stop::wfi;
  return Stop::limit;
}

Core::Stop Core::step() {
  skip_bp_ = true;  // the debugger steps off a breakpoint at pc
  const std::uint64_t before = instret_, traps = traps_;
  Stop s = Stop::limit;
  // One instruction retires, or one trap is entered.
  while (instret_ == before && traps_ == traps && !halt_) {
    s = run(cycles_ + 1);
    if (s != Stop::limit) break;
  }
  return s == Stop::limit ? Stop::step : s;
}

}  // namespace lensvp::rv32
