// The test finisher: how firmware ends a run with its verdict (SiFive's `sifive_test`, as on
// QEMU's virt board).  A 32-bit write at offset 0:
//   0x5555                PASS: the run stops here
//   (code << 16) | 0x3333 FAIL with a 16-bit code: the run stops here
// Any other value, offset or size answers a TLM error (an access fault for the core), and a
// read returns 0.  The first verdict stands (the run is stopping; a later write is refused).
#pragma once

#include <cstdint>
#include <optional>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "common/clock.h"
#include "common/published.h"

namespace lensvp::models {

class TestFinisher : public sc_core::sc_module, public Published {
 public:
  static constexpr std::uint32_t kSize = 0x1000;
  static constexpr std::uint32_t kPass = 0x5555, kFail = 0x3333;

  struct Verdict {
    bool pass = false;
    std::uint16_t code = 0;  // FAIL's code (0 for PASS)
    sc_core::sc_time at;     // when the write happened
  };

  tlm_utils::simple_target_socket<TestFinisher> bus;

  TestFinisher(sc_core::sc_module_name name, Clock bus_clock);

  const std::optional<Verdict>& verdict() const { return verdict_; }
  // `verdict` ("pass" / "fail" / null) and `code`.
  void publish(nlohmann::json& out) const override;

 private:
  void b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);

  Clock clk_;
  std::optional<Verdict> verdict_;
};

}  // namespace lensvp::models
