#include "control_regs/control_regs.h"

#include <nlohmann/json.hpp>

#include <sstream>

#include "common/sideband.h"

namespace lensvp::models {

namespace {
const char* const kMsgId = "lensvp/regs";

std::uint32_t load_le32(const unsigned char* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}
void store_le32(unsigned char* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}
}  // namespace

ControlRegs::ControlRegs(sc_core::sc_module_name name, Clock clk)
    : sc_module(name), bus("bus"), key_in("key_in"), irq("irq"), datapath("datapath"), decoder_in("decoder_in"),
      display_in("display_in"), clk_(std::move(clk)) {
  bus.register_b_transport(this, &ControlRegs::b_transport);
  key_in.register_b_transport(this, &ControlRegs::key_transport);
  for (auto* wires : {&datapath, &decoder_in, &display_in}) wires->register_b_transport(this, &ControlRegs::wire_transport);
  bus.register_transport_dbg(this, &ControlRegs::transport_dbg);
  irq.initialize(false);
  // irq is written by this one process only: the bus (CPU thread) and the datapath (its own
  // processes) both change the level, and a signal may have one driver.
  SC_METHOD(drive_irq);
  sensitive << irq_changed_;
  dont_initialize();
}

bool ControlRegs::decode(std::uint32_t offset, std::uint32_t& value) const {
  switch (offset) {
    case LENSVP_REG_ID: value = LENSVP_ID_VALUE; return true;
    case LENSVP_REG_CTRL: value = ctrl_; return true;
    case LENSVP_REG_STATUS: value = status_; return true;
    case LENSVP_REG_K: value = k_; return true;
    case LENSVP_REG_CENTRE: value = centre_; return true;
    case LENSVP_REG_NORM: value = norm_; return true;
    case LENSVP_REG_NORM_SHIFT: value = norm_shift_; return true;
    case LENSVP_REG_LUT_CTRL: value = lut_ctrl_; return true;
    case LENSVP_REG_IN_FRAMES: value = in_frames_; return true;
    case LENSVP_REG_OUT_FRAMES: value = out_frames_; return true;
    case LENSVP_REG_UNDERRUNS: value = underruns_; return true;
    case LENSVP_REG_IRQ_STATUS: value = irq_status_; return true;
    case LENSVP_REG_IRQ_MASK: value = irq_mask_; return true;
    case LENSVP_REG_TORN_FRAMES: value = torn_; return true;
    case LENSVP_REG_DROPPED_FRAMES: value = dropped_; return true;
    case LENSVP_REG_KEY: value = keys_.empty() ? 0u : (LENSVP_KEY_VALID | keys_.front()); return true;
    case LENSVP_REG_FW_STATUS: value = fw_status_; return true;
    default: return false;
  }
}

std::uint32_t ControlRegs::peek(std::uint32_t offset) const {
  std::uint32_t v = 0;
  decode(offset, v);
  return v;
}

void ControlRegs::b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  const std::uint64_t addr = trans.get_address();
  if (trans.get_data_length() != 4 || addr % 4 != 0 || trans.get_streaming_width() < 4) {
    trans.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
    return;
  }
  if (const unsigned char* be = trans.get_byte_enable_ptr()) {
    const unsigned int be_len = trans.get_byte_enable_length();
    for (unsigned int i = 0; i < 4; ++i) {
      if (be_len == 0 || be[i % be_len] != 0xFF) {
        trans.set_response_status(tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
        return;
      }
    }
  }
  std::uint32_t value = 0;
  if (addr > 0xFFFFFFFFull || !decode(static_cast<std::uint32_t>(addr), value)) {
    trans.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return;
  }
  const auto offset = static_cast<std::uint32_t>(addr);
  if (trans.is_read()) {
    store_le32(trans.get_data_ptr(), value);
    if (offset == LENSVP_REG_KEY && !keys_.empty()) keys_.pop_front();  // the read pops
  } else if (trans.is_write()) {
    write_reg(offset, load_le32(trans.get_data_ptr()));
  }
  delay += clk_.cycles(1);
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
}

// Debug reads only (aligned words, no side effects, untimed); debug writes are refused so
// that a debugger cannot clear IRQ_STATUS by accident.
unsigned int ControlRegs::transport_dbg(tlm::tlm_generic_payload& trans) {
  const std::uint64_t addr = trans.get_address();
  const unsigned int len = trans.get_data_length();
  if (!trans.is_read() || addr % 4 != 0 || len % 4 != 0) return 0;
  unsigned int done = 0;
  for (; done < len; done += 4) {
    std::uint32_t v = 0;
    if (addr + done > 0xFFFFFFFFull || !decode(static_cast<std::uint32_t>(addr + done), v)) break;
    store_le32(trans.get_data_ptr() + done, v);
  }
  return done;
}

void ControlRegs::write_reg(std::uint32_t offset, std::uint32_t value) {
  switch (offset) {
    case LENSVP_REG_CTRL: write_ctrl(value); break;
    case LENSVP_REG_K: k_ = value; config_changed_.notify(sc_core::SC_ZERO_TIME); break;
    case LENSVP_REG_CENTRE: centre_ = value; config_changed_.notify(sc_core::SC_ZERO_TIME); break;
    case LENSVP_REG_NORM: norm_ = value; config_changed_.notify(sc_core::SC_ZERO_TIME); break;
    case LENSVP_REG_NORM_SHIFT:
      norm_shift_ = value & LENSVP_NORM_SHIFT_MASK;
      config_changed_.notify(sc_core::SC_ZERO_TIME);
      break;
    case LENSVP_REG_LUT_CTRL:
      lut_ctrl_ = value & LENSVP_LUT_CTRL_VALID;
      config_changed_.notify(sc_core::SC_ZERO_TIME);
      break;
    case LENSVP_REG_IRQ_STATUS:
      irq_status_ &= ~(value & LENSVP_IRQ_ALL);  // write 1 to clear
      update_irq();
      break;
    case LENSVP_REG_IRQ_MASK:
      irq_mask_ = value & LENSVP_IRQ_ALL;
      update_irq();
      break;
    case LENSVP_REG_FW_STATUS: fw_status_ = value; break;
    default: {
      // Read-only: ignored, answered OK (firmware writing a whole struct must not fault),
      // but said once per register so that a wrong driver is visible.
      const std::size_t i = offset / 4;
      if (!ro_write_warned_[i]) {
        ro_write_warned_[i] = true;
        std::ostringstream msg;
        msg << name() << ": write 0x" << std::hex << value << " to read-only register at offset 0x" << offset
            << " ignored (reported once per register)";
        SC_REPORT_WARNING(kMsgId, msg.str().c_str());
      }
      break;
    }
  }
}

void ControlRegs::write_ctrl(std::uint32_t value) {
  std::uint32_t v = value & LENSVP_CTRL_WRITABLE;
  std::uint32_t status = status_ & ~(LENSVP_STATUS_ERR_CONFIG | LENSVP_STATUS_ERR_NO_LUT);
  // The two checks re-run on every CTRL write: the error bits say what the last write did.
  if (((v & LENSVP_CTRL_INTERP_MASK) >> LENSVP_CTRL_INTERP_SHIFT) == LENSVP_INTERP_INVALID)
    status |= LENSVP_STATUS_ERR_CONFIG;
  if ((v & LENSVP_CTRL_ENABLE) && !(lut_ctrl_ & LENSVP_LUT_CTRL_VALID)) {
    v &= ~LENSVP_CTRL_ENABLE;  // refused: the datapath would run on an empty table
    status |= LENSVP_STATUS_ERR_NO_LUT;
  }
  ctrl_ = v;
  set_status(status);
  config_changed_.notify(sc_core::SC_ZERO_TIME);
}

ControlRegs::Config ControlRegs::config() const {
  Config c;
  c.enable = (ctrl_ & LENSVP_CTRL_ENABLE) != 0;
  c.interp = static_cast<int>((ctrl_ & LENSVP_CTRL_INTERP_MASK) >> LENSVP_CTRL_INTERP_SHIFT);
  c.swap = static_cast<int>((ctrl_ & LENSVP_CTRL_SWAP) >> LENSVP_CTRL_SWAP_SHIFT);
  c.k_q16 = k_;
  c.cx2 = static_cast<std::int32_t>((centre_ & LENSVP_CENTRE_CX2_MASK) >> LENSVP_CENTRE_CX2_SHIFT);
  c.cy2 = static_cast<std::int32_t>((centre_ & LENSVP_CENTRE_CY2_MASK) >> LENSVP_CENTRE_CY2_SHIFT);
  c.norm = norm_;
  c.norm_shift = static_cast<int>(norm_shift_);
  c.lut_valid = (lut_ctrl_ & LENSVP_LUT_CTRL_VALID) != 0;
  return c;
}

void ControlRegs::set_status(std::uint32_t value) {
  value &= LENSVP_STATUS_DEFINED;
  const std::uint32_t new_errors = value & ~status_ & LENSVP_STATUS_ERR_MASK;
  status_ = value;
  ever_running_ |= (value & LENSVP_STATUS_RUNNING) != 0;
  if (new_errors) {
    raise(LENSVP_IRQ_ERROR);
    on_error(new_errors);
  }
}

void ControlRegs::set_status_bits(std::uint32_t mask, bool on) { set_status(on ? (status_ | mask) : (status_ & ~mask)); }

void ControlRegs::set_banks(int write_bank, int read_bank) {
  std::uint32_t s = status_ & ~(LENSVP_STATUS_WRITE_BANK | LENSVP_STATUS_READ_BANK);
  if (write_bank) s |= LENSVP_STATUS_WRITE_BANK;
  if (read_bank) s |= LENSVP_STATUS_READ_BANK;
  set_status(s);
}

void ControlRegs::count_in_frame() { ++in_frames_; }
void ControlRegs::count_out_frame() { ++out_frames_; }
void ControlRegs::add_underruns(std::uint32_t n) { underruns_ += n; }
void ControlRegs::count_torn() { ++torn_; }
void ControlRegs::count_dropped() { ++dropped_; }

void ControlRegs::key_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time&) {
  if (gp.get_command() != tlm::TLM_WRITE_COMMAND || gp.get_data_length() != 1 || gp.get_byte_enable_ptr())
    return gp.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
  gp.set_response_status(push_key(*gp.get_data_ptr()) ? tlm::TLM_OK_RESPONSE : tlm::TLM_GENERIC_ERROR_RESPONSE);
}

void ControlRegs::wire_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time&) {
  switch (gp.get_address()) {
    case kConfig: sideband_answer(gp, config()); return;
    case kStatusSet:
    case kStatusClear: {
      std::uint32_t mask = 0;
      if (sideband_value(gp, mask)) set_status_bits(mask, gp.get_address() == kStatusSet);
      return;
    }
    case kBanks: {
      Banks b{};
      if (sideband_value(gp, b)) set_banks(b.write_bank, b.read_bank);
      return;
    }
    case kInFrame:
    case kInDropped: {
      std::int32_t frame = 0;
      if (!sideband_value(gp, frame)) return;
      if (gp.get_address() == kInDropped) return count_dropped();
      count_in_frame();
      raise(LENSVP_IRQ_IN_FRAME_END);
      return;
    }
    case kOutFrame: {
      OutFrame f{};
      if (!sideband_value(gp, f)) return;
      count_out_frame();
      if (f.underruns) add_underruns(f.underruns);
      if (f.torn) count_torn();
      raise(LENSVP_IRQ_VSYNC);
      return;
    }
    default: gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
  }
}

bool ControlRegs::push_key(std::uint8_t code) {
  if (keys_.size() >= LENSVP_KEY_FIFO_DEPTH) {
    ++keys_dropped_;
    return false;
  }
  keys_.push_back(code);
  raise(LENSVP_IRQ_KEY);
  return true;
}

void ControlRegs::raise(std::uint32_t irq_bits) {
  irq_status_ |= irq_bits & LENSVP_IRQ_ALL;
  update_irq();
}

void ControlRegs::update_irq() {
  irq_level_ = (irq_status_ & irq_mask_) != 0;
  if (sc_core::sc_is_running())
    irq_changed_.notify();  // immediate: the signal changes in the same delta as a direct write
  else
    irq.initialize(irq_level_);  // before simulation the port may not be bound yet
}

void ControlRegs::drive_irq() { irq.write(irq_level_); }

void ControlRegs::publish(nlohmann::json& out) const {
  out["keys_queued"] = keys_.size();
  out["keys_dropped"] = keys_dropped_;
  out["irq_pending"] = irq_level_;
}

}  // namespace lensvp::models
