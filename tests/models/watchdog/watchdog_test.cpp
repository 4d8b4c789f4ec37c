// The watchdog: it expires TIMEOUT ticks after EN or the last kick (a timed event, exactly
// then), stops the simulation there; kicks restart it, EN is sticky, a wrong key is refused.
// Each test is its own process (ctest).
#include <gtest/gtest.h>

#include "support/word_writer.h"

#include "watchdog/watchdog.h"

using namespace lensvp;
using models::Watchdog;

namespace {
sc_core::sc_time us(double n) { return sc_core::sc_time(n, sc_core::SC_US); }

struct Bench {
  test::WordWriter w{"w"};
  Watchdog wdt{"wdt", models::Clock{"mtime", 1.0}, models::Clock{"cpu", 50}};
  Bench() { w.bus.bind(wdt.bus); }
};
}  // namespace

TEST(Watchdog, ExpiresTimeoutTicksAfterTheLastKickAndStopsTheRun) {
  Bench b;
  b.w.script = {{us(0), Watchdog::kTimeout, 100}, {us(0), Watchdog::kCtrl, 1}, {us(60), Watchdog::kKick, Watchdog::kKickKey},
                {us(120), Watchdog::kKick, Watchdog::kKickKey}, {us(150), Watchdog::kCtrl, 0}};
  sc_core::sc_time expired_at;
  b.wdt.on_expire.attach([&](sc_core::sc_time t) { expired_at = t; });
  sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_MS));
  ASSERT_TRUE(b.wdt.expired());
  // The last kick at 120 us (+ its bus cycle, 20 ns) gives 100 ticks of 1 us.
  EXPECT_EQ(*b.wdt.expired(), us(220) + sc_core::sc_time(20, sc_core::SC_NS));
  EXPECT_EQ(expired_at, *b.wdt.expired());
  EXPECT_EQ(sc_core::sc_time_stamp(), *b.wdt.expired()) << "the run stopped there, not at 1 ms";
  EXPECT_EQ(b.wdt.kicks(), 2u);
  EXPECT_TRUE(b.wdt.running()) << "writing 0 to CTRL does not disarm it";
}

TEST(Watchdog, AWrongKeyIsRefusedAndDoesNotKick) {
  Bench b;
  b.w.script = {{us(0), Watchdog::kTimeout, 50}, {us(0), Watchdog::kCtrl, 1}, {us(40), Watchdog::kKick, 0x1234},
                {us(40), Watchdog::kRemaining, 7}};
  sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_MS));
  ASSERT_EQ(b.w.answers.size(), 4u);
  EXPECT_EQ(b.w.answers[2], tlm::TLM_GENERIC_ERROR_RESPONSE);
  EXPECT_EQ(b.w.answers[3], tlm::TLM_GENERIC_ERROR_RESPONSE) << "REMAINING is read-only";
  ASSERT_TRUE(b.wdt.expired());
  EXPECT_EQ(*b.wdt.expired(), us(50) + sc_core::sc_time(20, sc_core::SC_NS));
  EXPECT_EQ(b.wdt.kicks(), 0u);
}

TEST(Watchdog, NeverStartedNeverExpires) {
  Bench b;
  b.w.script = {{us(0), Watchdog::kTimeout, 10}, {us(5), Watchdog::kKick, Watchdog::kKickKey}};
  sc_core::sc_start(sc_core::sc_time(1, sc_core::SC_MS));
  EXPECT_FALSE(b.wdt.expired());
  EXPECT_EQ(sc_core::sc_time_stamp(), sc_core::sc_time(1, sc_core::SC_MS));
}
