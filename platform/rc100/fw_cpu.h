// The firmware CPU: runs the C firmware (sw/) compiled for the host in an SC_THREAD.  The
// firmware's HAL (sw/include/lensvp_hal.h) is implemented here: every register or block-RAM
// access is a TLM transaction on `bus` (bound to the router) with its timing, kept in a
// tlm_quantumkeeper's local time; hal_wait_for_interrupt() synchronises and suspends the
// thread until `irq` (ControlRegs' level output) is high.  One CPU per process (the HAL is
// C: it reaches the CPU through a process-wide pointer).
#pragma once

#include <functional>

#include <cstdint>
#include <ostream>
#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/tlm_quantumkeeper.h>

#include "common/clock.h"
#include "lensvp_fw.h"

namespace lensvp::platform {

class FirmwareCpu : public sc_core::sc_module {
 public:
  static constexpr unsigned kCyclesPerAccess = 4;  // issue + bus + write-back, CPU clock

  tlm_utils::simple_initiator_socket<FirmwareCpu> bus;
  sc_core::sc_in<bool> irq;

  SC_HAS_PROCESS(FirmwareCpu);
  FirmwareCpu(sc_core::sc_module_name name, models::Clock clk, const lensvp_fw_config& cfg,
              std::ostream* trace = nullptr);
  ~FirmwareCpu() override;

  std::uint64_t accesses() const { return accesses_; }
  std::uint64_t interrupts() const { return interrupts_; }
  std::uint64_t boot_accesses() const { return boot_accesses_; }  // bus accesses of the boot
  int boot_result() const { return boot_result_; }
  bool booted() const { return booted_; }
  sc_core::sc_time boot_done_time() const { return boot_done_; }  // simulated time the boot finished

  // Run traces: each bus access (issued at `at`, response back at `done`) and the interrupt
  // handler's entries and exits (and the end of the boot, as a first exit), in simulated time.
  std::function<void(sc_core::sc_time at, sc_core::sc_time done, bool write, std::uint32_t addr, std::uint32_t value)>
      on_access;
  std::function<void(bool entered, sc_core::sc_time at)> on_handler;

  // The HAL, as the firmware calls it.
  void write32(std::uint32_t addr, std::uint32_t value);
  std::uint32_t read32(std::uint32_t addr);
  void wait_for_interrupt();

 private:
  void run();
  void access(tlm::tlm_command cmd, std::uint32_t addr, std::uint32_t& value);

  models::Clock clk_;
  lensvp_fw_config cfg_;
  std::ostream* trace_;
  tlm_utils::tlm_quantumkeeper qk_;
  std::uint64_t accesses_ = 0, interrupts_ = 0, boot_accesses_ = 0;
  int boot_result_ = 0;
  bool booted_ = false;
  sc_core::sc_time boot_done_;
};

}  // namespace lensvp::platform
