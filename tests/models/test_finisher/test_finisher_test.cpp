// The test finisher: PASS and FAIL(code) stop the simulation where they are written; any other
// value, size or offset is a bus error and changes nothing.  Each test is its own process.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include "support/word_writer.h"

#include "test_finisher/test_finisher.h"

using namespace lensvp;

namespace {
sc_core::sc_time us(double n) { return sc_core::sc_time(n, sc_core::SC_US); }

struct Bench {
  test::WordWriter w{"w"};
  models::TestFinisher f{"finisher", models::Clock{"cpu", 50}};
  Bench() { w.bus.bind(f.bus); }
};
}  // namespace

TEST(TestFinisher, FailWithACodeStopsTheRunWhereItIsWritten) {
  Bench b;
  b.w.script = {{us(10), 0, 0x1234}, {us(20), 4, 0x5555}, {us(30), 0, (42u << 16) | 0x3333}, {us(40), 0, 0x5555}};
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
  b.w.script = {{us(10), 0, 0x10005555}, {us(20), 0, 0x5555}};
  sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_MS));
  ASSERT_TRUE(b.f.verdict());
  EXPECT_TRUE(b.f.verdict()->pass);
  EXPECT_EQ(b.w.answers.front(), tlm::TLM_GENERIC_ERROR_RESPONSE);
  EXPECT_EQ(sc_core::sc_time_stamp(), sc_core::sc_time(20, sc_core::SC_US));
}
