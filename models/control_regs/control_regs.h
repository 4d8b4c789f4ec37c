// The correction hardware's control/status register block (map: sw/include/lensvp_regs.h).
//
// Bus side: 32-bit registers, 4-byte aligned accesses only, 1 clock cycle each.  Hardware
// side: the datapath's wires to the block are side-band TLM sockets (common/sideband.h) —
// `datapath` (the pipeline latches the decoded fields, drives STATUS), `decoder_in` (an input
// frame completed or dropped), `display_in` (an output frame shown) — so --diagram draws them;
// the same state is reachable by C++ (config(), set_status_bits(), count_*(), raise()) for
// unit tests.
#pragma once

#include "common/probe.h"
#include "common/published.h"

#include <array>
#include <cstdint>
#include <deque>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "common/clock.h"
#include "lensvp_regs.h"

namespace lensvp::models {

class ControlRegs : public sc_core::sc_module, public Published {
 public:
  // Counters and resources for --stats (`counters.<name>`).
  void publish(nlohmann::json& out) const override;
  tlm_utils::simple_target_socket<ControlRegs> bus;
  // The keyboard controller's port: a one-byte write pushes a key code into the KEY FIFO
  // (TLM_GENERIC_ERROR_RESPONSE when it is full: the press is dropped and counted).
  tlm_utils::simple_target_socket_optional<ControlRegs> key_in;  // (unbound on a board without a keyboard)
  sc_core::sc_out<bool> irq;  // level: (IRQ_STATUS & IRQ_MASK) != 0

  // The datapath's wires (side-band: the address names the wire, the data is its value).
  enum Wire : std::uint64_t {
    kConfig = 0x00,       // READ Config: the decoded fields the pipeline latches at vsync
    kStatusSet = 0x10,    // WRITE uint32 mask: STATUS bits on (an ERR_* 0 -> 1 raises IRQ ERROR)
    kStatusClear = 0x14,  // WRITE uint32 mask: STATUS bits off
    kBanks = 0x18,        // WRITE Banks: STATUS.WRITE_BANK / READ_BANK
    kInFrame = 0x20,      // WRITE int32 frame: an input frame complete (IN_FRAMES, IRQ IN_FRAME_END)
    kInDropped = 0x24,    // WRITE int32 frame: an input frame dropped (DROPPED_FRAMES)
    kOutFrame = 0x28,     // WRITE OutFrame: an output frame shown (OUT_FRAMES, UNDERRUNS, TORN, IRQ VSYNC)
  };
  struct Banks {
    std::int32_t write_bank, read_bank;
  };
  struct OutFrame {
    std::uint32_t underruns, torn;  // late pixels; torn != 0: rows of two input frames
  };
  tlm_utils::simple_target_socket_optional<ControlRegs> datapath;    // the distortion pipeline
  tlm_utils::simple_target_socket_optional<ControlRegs> decoder_in;  // the video decoder
  tlm_utils::simple_target_socket_optional<ControlRegs> display_in;  // the display (VGA DAC)

  // The registers as the datapath sees them (fields decoded, no validation beyond the two
  // checks this block makes itself: INTERP == 3 and ENABLE without a valid LUT).
  struct Config {
    bool enable;
    int interp;      // LENSVP_INTERP_*; 3 is kept as written (STATUS.ERR_CONFIG is set)
    int swap;        // LENSVP_SWAP_*
    std::uint32_t k_q16;
    std::int32_t cx2, cy2;  // half pixels, 0..65535
    std::uint32_t norm;
    int norm_shift;  // 0..63
    bool lut_valid;
  };

  SC_HAS_PROCESS(ControlRegs);
  ControlRegs(sc_core::sc_module_name name, Clock clk);

  Config config() const;
  // Notified (delta) on every bus write to CTRL, K, CENTRE, NORM, NORM_SHIFT or LUT_CTRL.
  sc_core::sc_event& config_changed() { return config_changed_; }

  // Sets or clears STATUS bits.  An ERR_* bit going 0 -> 1 also raises IRQ ERROR and calls
  // on_error with the new ERR_* bits.
  void set_status_bits(std::uint32_t mask, bool on);
  Probe<std::uint32_t> on_error;
  bool ever_running() const { return ever_running_; }  // STATUS.RUNNING was set at some time
  void set_banks(int write_bank, int read_bank);
  void count_in_frame();
  void count_out_frame();
  void add_underruns(std::uint32_t n);
  void count_torn();
  void count_dropped();
  // A key event from the keyboard: queued (LENSVP_KEY_FIFO_DEPTH; a full FIFO drops it and
  // returns false) and IRQ KEY raised.  Bus reads of KEY pop the FIFO.
  bool push_key(std::uint8_t code);
  std::size_t keys_queued() const { return keys_.size(); }
  std::uint64_t keys_dropped() const { return keys_dropped_; }
  // Sets IRQ_STATUS bits (LENSVP_IRQ_*) and updates irq.
  void raise(std::uint32_t irq_bits);

  // Raw register value by offset, as a bus read would return it (no side effects).
  std::uint32_t peek(std::uint32_t offset) const;
  // The interrupt line's level as the registers drive it: IRQ_STATUS & IRQ_MASK != 0 (the
  // signal follows in the same delta).
  bool irq_pending() const { return irq_level_; }

 private:
  void key_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  void wire_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  void b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  unsigned int transport_dbg(tlm::tlm_generic_payload& trans);
  bool decode(std::uint32_t offset, std::uint32_t& value) const;
  void write_reg(std::uint32_t offset, std::uint32_t value);
  void write_ctrl(std::uint32_t value);
  void set_status(std::uint32_t value);
  void update_irq();
  void drive_irq();

  Clock clk_;
  std::uint32_t ctrl_ = 0, status_ = 0, k_ = 0, centre_ = 0, norm_ = 0, norm_shift_ = 0, lut_ctrl_ = 0;
  std::uint32_t in_frames_ = 0, out_frames_ = 0, underruns_ = 0, torn_ = 0, dropped_ = 0;
  std::uint32_t irq_status_ = 0, irq_mask_ = 0, fw_status_ = 0;
  std::deque<std::uint8_t> keys_;
  std::uint64_t keys_dropped_ = 0;
  std::array<bool, LENSVP_REG_COUNT> ro_write_warned_{};
  bool irq_level_ = false, ever_running_ = false;
  sc_core::sc_event irq_changed_;
  sc_core::sc_event config_changed_;
};

}  // namespace lensvp::models
