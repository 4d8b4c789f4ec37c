// The host firmware CPU on a bus that answers every access with an error: the C firmware has no
// trap to take a bus error (the rv32 core does), so the CPU must stop the run with an error,
// not warn and go on with whatever the failed read left.
#include <gtest/gtest.h>

#include <string>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "rc100/fw_cpu.h"

namespace lensvp::platform {
namespace {

struct ErrorBus : sc_core::sc_module {
  tlm_utils::simple_target_socket<ErrorBus> socket;
  unsigned accesses = 0;
  explicit ErrorBus(sc_core::sc_module_name n) : sc_module(n), socket("socket") {
    socket.register_b_transport(this, &ErrorBus::b_transport);
  }
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time&) {
    ++accesses;
    gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
  }
};

TEST(FirmwareCpuBus, AFailedAccessIsAnErrorThatStopsTheRun) {
  lensvp_fw_config cfg;
  lensvp_fw_default_config(&cfg);
  FirmwareCpu cpu("cpu", models::Clock{"core", 25.175}, cfg, nullptr);
  ErrorBus bus("bus");
  sc_core::sc_signal<bool> irq("irq");
  cpu.bus.bind(bus.socket);
  cpu.irq.bind(irq);
  std::string msg;
  try {
    sc_core::sc_start();
  } catch (const sc_core::sc_report& r) {
    msg = r.get_msg_type();
  }
  EXPECT_EQ(msg, "lensvp/cpu") << "the first failed access ends the run";
  EXPECT_EQ(bus.accesses, 1u);
}

}  // namespace
}  // namespace lensvp::platform
