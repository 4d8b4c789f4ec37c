// The test finisher: PASS and FAIL(code) stop the simulation where they are written; any other
// value, size or offset is a bus error and changes nothing.  Each test is its own process.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <tlm_utils/simple_initiator_socket.h>

#include "test_finisher/test_finisher.h"

using namespace lensvp;

namespace {
struct Writer : sc_core::sc_module {
  tlm_utils::simple_initiator_socket<Writer> bus{"bus"};
  std::vector<std::pair<std::uint64_t, std::uint32_t>> script;  // address, value; 10 us apart
  std::vector<tlm::tlm_response_status> answers;
  SC_HAS_PROCESS(Writer);
  explicit Writer(sc_core::sc_module_name n) : sc_module(n) { SC_THREAD(run); }
  void run() {
    for (const auto& [addr, v] : script) {
      wait(10, sc_core::SC_US);
      std::uint32_t value = v;
      tlm::tlm_generic_payload gp;
      gp.set_command(tlm::TLM_WRITE_COMMAND);
      gp.set_address(addr);
      gp.set_data_ptr(reinterpret_cast<unsigned char*>(&value));
      gp.set_data_length(4);
      gp.set_streaming_width(4);
      sc_core::sc_time d = sc_core::SC_ZERO_TIME;
      bus->b_transport(gp, d);
      answers.push_back(gp.get_response_status());
    }
  }
};

struct Bench {
  Writer w{"w"};
  models::TestFinisher f{"finisher", models::Clock{"cpu", 50}};
  Bench() { w.bus.bind(f.bus); }
};
}  // namespace

TEST(TestFinisher, FailWithACodeStopsTheRunWhereItIsWritten) {
  Bench b;
  b.w.script = {{0, 0x1234}, {4, 0x5555}, {0, (42u << 16) | 0x3333}, {0, 0x5555}};
  sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_MS));
  ASSERT_TRUE(b.f.verdict());
  EXPECT_FALSE(b.f.verdict()->pass);
  EXPECT_EQ(b.f.verdict()->code, 42);
  EXPECT_EQ(b.f.verdict()->at, sc_core::sc_time(30, sc_core::SC_US) + sc_core::sc_time(20, sc_core::SC_NS));
  EXPECT_EQ(sc_core::sc_time_stamp(), sc_core::sc_time(30, sc_core::SC_US)) << "stopped there, not at 1 ms";
  ASSERT_EQ(b.w.answers.size(), 3u) << "the fourth write never happened";
  EXPECT_EQ(b.w.answers[0], tlm::TLM_GENERIC_ERROR_RESPONSE) << "0x1234 is neither PASS nor FAIL";
  EXPECT_EQ(b.w.answers[1], tlm::TLM_ADDRESS_ERROR_RESPONSE) << "offset 4 is no register";
  nlohmann::json j;
  b.f.publish(j);
  EXPECT_EQ(j["verdict"], "fail");
  EXPECT_EQ(j["code"], 42);
}

TEST(TestFinisher, PassStopsTheRunAndAPassWithHighBitsIsRefused) {
  Bench b;
  b.w.script = {{0, 0x10005555}, {0, 0x5555}};
  sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_MS));
  ASSERT_TRUE(b.f.verdict());
  EXPECT_TRUE(b.f.verdict()->pass);
  EXPECT_EQ(b.w.answers.front(), tlm::TLM_GENERIC_ERROR_RESPONSE);
  EXPECT_EQ(sc_core::sc_time_stamp(), sc_core::sc_time(20, sc_core::SC_US));
}
