#include "test_finisher/test_finisher.h"

#include <nlohmann/json.hpp>

#include "common/word_register.h"

namespace lensvp::models {

TestFinisher::TestFinisher(sc_core::sc_module_name name, Clock bus_clock)
    : sc_module(name), bus("bus"), clk_(std::move(bus_clock)) {
  bus.register_b_transport(this, &TestFinisher::b_transport);
}

void TestFinisher::b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  if (!word_access(trans)) return;
  if (trans.get_address() != 0) {
    trans.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return;
  }
  delay += clk_.cycles(1);
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
  if (trans.get_command() == tlm::TLM_READ_COMMAND) put_word(trans.get_data_ptr(), 0);
  if (trans.get_command() != tlm::TLM_WRITE_COMMAND) return;
  const std::uint32_t v = get_word(trans.get_data_ptr());
  const std::uint32_t kind = v & 0xFFFF;
  if (verdict_ || (kind != kPass && kind != kFail) || (kind == kPass && v != kPass)) {
    trans.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    return;
  }
  verdict_ = Verdict{kind == kPass, std::uint16_t(v >> 16), sc_core::sc_time_stamp() + delay};
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
  sc_core::sc_stop();  // (the writer's thread reaches its next wait, then the kernel stops)
}

void TestFinisher::publish(nlohmann::json& out) const {
  out["verdict"] = verdict_ ? nlohmann::json(verdict_->pass ? "pass" : "fail") : nlohmann::json(nullptr);
  out["code"] = verdict_ ? nlohmann::json(verdict_->code) : nlohmann::json(nullptr);
}

}  // namespace lensvp::models
