#include "rc100/fw_cpu.h"

#include <sstream>

#include "lensvp_hal.h"
#include "rc100/bus_trace.h"

namespace lensvp::platform {

namespace {
FirmwareCpu* g_cpu = nullptr;  // the CPU the firmware's HAL talks to
}  // namespace

FirmwareCpu::FirmwareCpu(sc_core::sc_module_name name, models::Clock clk, const lensvp_fw_config& cfg,
                         std::ostream* trace)
    : sc_module(name), bus("bus"), irq("irq"), clk_(std::move(clk)), cfg_(cfg), trace_(trace) {
  if (g_cpu) SC_REPORT_ERROR("lensvp/cpu", "one firmware CPU per process (the HAL is C)");
  g_cpu = this;
  SC_THREAD(run);
}

FirmwareCpu::~FirmwareCpu() {
  if (g_cpu == this) g_cpu = nullptr;
}

void FirmwareCpu::run() {
  qk_.reset();
  boot_result_ = lensvp_fw_boot(&cfg_);
  booted_ = true;
  boot_accesses_ = accesses_;
  boot_done_ = qk_.get_current_time();
  if (on_handler) on_handler(false, boot_done_);  // the boot is over: from now on, interrupts
  for (;;) {
    wait_for_interrupt();
    ++interrupts_;
    if (on_handler) on_handler(true, qk_.get_current_time());
    lensvp_fw_isr();
    if (on_handler) on_handler(false, qk_.get_current_time());
  }
}

void FirmwareCpu::access(tlm::tlm_command cmd, std::uint32_t addr, std::uint32_t& value) {
  tlm::tlm_generic_payload gp;
  unsigned char data[4];
  for (int i = 0; i < 4; ++i) data[i] = static_cast<unsigned char>(value >> (8 * i));
  gp.set_command(cmd);
  gp.set_address(addr);
  gp.set_data_ptr(data);
  gp.set_data_length(4);
  gp.set_streaming_width(4);
  gp.set_byte_enable_ptr(nullptr);
  gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  sc_core::sc_time delay = qk_.get_local_time() + clk_.cycles(kCyclesPerAccess);
  const sc_core::sc_time at = sc_core::sc_time_stamp() + delay;  // when the access issues
  bus->b_transport(gp, delay);
  qk_.set(delay);
  ++accesses_;
  if (cmd == tlm::TLM_READ_COMMAND)
    value = std::uint32_t(data[0]) | std::uint32_t(data[1]) << 8 | std::uint32_t(data[2]) << 16 |
            std::uint32_t(data[3]) << 24;
  if (trace_) write_bus_trace(*trace_, at, cmd == tlm::TLM_WRITE_COMMAND, addr, value, gp.is_response_ok());
  if (on_access) on_access(at, sc_core::sc_time_stamp() + delay, cmd == tlm::TLM_WRITE_COMMAND, addr, value);
  if (!gp.is_response_ok()) {
    // A bus error: the host-compiled firmware has no trap to take it (the rv32 core does), so
    // the run cannot go on as the firmware expects.
    std::ostringstream m;
    m << "firmware " << (cmd == tlm::TLM_READ_COMMAND ? "read" : "write") << " at 0x" << std::hex << addr
      << " failed: " << gp.get_response_string();
    SC_REPORT_ERROR("lensvp/cpu", m.str().c_str());
  }
  if (qk_.need_sync()) qk_.sync();
}

void FirmwareCpu::write32(std::uint32_t addr, std::uint32_t value) { access(tlm::TLM_WRITE_COMMAND, addr, value); }

std::uint32_t FirmwareCpu::read32(std::uint32_t addr) {
  std::uint32_t v = 0;
  access(tlm::TLM_READ_COMMAND, addr, v);
  return v;
}

void FirmwareCpu::wait_for_interrupt() {
  qk_.sync();  // local time catches up: the CPU idles from here
  while (!irq.read()) wait(irq.posedge_event());
  qk_.reset();
}

}  // namespace lensvp::platform

// The firmware's HAL on the host.
extern "C" {
void hal_write32(uint32_t addr, uint32_t value) { lensvp::platform::g_cpu->write32(addr, value); }
uint32_t hal_read32(uint32_t addr) { return lensvp::platform::g_cpu->read32(addr); }
void hal_wait_for_interrupt(void) { lensvp::platform::g_cpu->wait_for_interrupt(); }
}
