// The protocol checker itself: one test per rule, with a target (or initiator) that breaks
// it and one that keeps it — the rule must be reported exactly when it is broken.  Reports
// are displayed, not thrown, here so that a test can count them; the last test checks that
// by default a report stops the run.
#include <gtest/gtest.h>

#include <functional>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "support/test_initiator.h"
#include "tlm_check/tlm_checker.h"

namespace lensvp {
namespace {

using models::TlmChecker;
using Rule = TlmChecker::Rule;
using sc_core::sc_time;
using sc_core::SC_NS;

// A target whose answers the test writes.
struct ScriptedTarget : sc_core::sc_module {
  tlm_utils::simple_target_socket<ScriptedTarget> socket;
  std::function<void(tlm::tlm_generic_payload&, sc_time&)> on_b;
  std::function<bool(tlm::tlm_generic_payload&, tlm::tlm_dmi&)> on_dmi;
  std::function<unsigned(tlm::tlm_generic_payload&)> on_dbg;
  unsigned char mem[64] = {};
  unsigned char other[64] = {};

  explicit ScriptedTarget(sc_core::sc_module_name n) : sc_module(n), socket("socket") {
    // Defaults: a well-behaved 64-byte memory.
    on_b = [](tlm::tlm_generic_payload& gp, sc_time& d) {
      d += sc_time(10, SC_NS);
      gp.set_response_status(tlm::TLM_OK_RESPONSE);
    };
    on_dmi = [this](tlm::tlm_generic_payload&, tlm::tlm_dmi& dmi) {
      dmi.set_dmi_ptr(mem);
      dmi.set_start_address(0);
      dmi.set_end_address(63);
      dmi.allow_read_write();
      return true;
    };
    on_dbg = [](tlm::tlm_generic_payload& gp) { return gp.get_data_length(); };
    socket.register_b_transport(this, &ScriptedTarget::b);
    socket.register_get_direct_mem_ptr(this, &ScriptedTarget::dmi);
    socket.register_transport_dbg(this, &ScriptedTarget::dbg);
  }
  void b(tlm::tlm_generic_payload& gp, sc_time& d) { on_b(gp, d); }
  bool dmi(tlm::tlm_generic_payload& gp, tlm::tlm_dmi& d) { return on_dmi(gp, d); }
  unsigned dbg(tlm::tlm_generic_payload& gp) { return on_dbg(gp); }
};

struct Bench {
  test::TestInitiator init{"init"};
  TlmChecker check{"check"};
  ScriptedTarget target{"target"};
  Bench() {
    sc_core::sc_report_handler::set_actions(TlmChecker::kMsgId, sc_core::SC_ERROR, sc_core::SC_DISPLAY);
    init.socket.bind(check.in);
    check.out.bind(target.socket);
  }
  // Runs body in the initiator's thread; returns the violations of `rule`, expecting no other.
  std::uint64_t run(Rule rule, std::function<void(test::TestInitiator&)> body) {
    init.body = std::move(body);
    sc_core::sc_start();
    EXPECT_EQ(check.violations(), check.violations(rule)) << "only " << TlmChecker::to_string(rule) << " broken";
    return check.violations(rule);
  }
};

// A b_transport with every attribute set; `edit` changes it before it is sent.
tlm::tlm_response_status send(test::TestInitiator& i, std::function<void(tlm::tlm_generic_payload&)> edit,
                              sc_time delay = sc_core::SC_ZERO_TIME) {
  static unsigned char data[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  tlm::tlm_generic_payload gp;
  gp.set_command(tlm::TLM_WRITE_COMMAND);
  gp.set_address(0);
  gp.set_data_ptr(data);
  gp.set_data_length(4);
  gp.set_streaming_width(4);
  gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  if (edit) edit(gp);
  i.socket->b_transport(gp, delay);
  return gp.get_response_status();
}

TEST(TlmChecker, WellBehavedTrafficIsNotReported) {
  Bench b;
  EXPECT_EQ(b.run(Rule::command, [](test::TestInitiator& i) {
    EXPECT_EQ(send(i, nullptr), tlm::TLM_OK_RESPONSE);
    tlm::tlm_dmi d;
    EXPECT_TRUE(i.dmi(8, d));
    unsigned char buf[4];
    EXPECT_EQ(i.debug(tlm::TLM_READ_COMMAND, 0, buf, 4), 4u);
  }), 0u);
  EXPECT_EQ(TlmChecker::total_violations(), 0u);
}

TEST(TlmChecker, ReportsACommandThatIsNoCommand) {
#ifdef LENSVP_SANITIZED
  // Reading a tlm_command that is none of its values is undefined behaviour, which UBSan stops
  // at before the checker can report it; the release and checked builds run this.
  GTEST_SKIP() << "an out-of-range enum is undefined behaviour under UBSan";
#endif
  Bench b;
  EXPECT_EQ(b.run(Rule::command, [](test::TestInitiator& i) {
    send(i, [](tlm::tlm_generic_payload& gp) { gp.set_command(tlm::tlm_command(7)); });
  }), 1u);
}

TEST(TlmChecker, ReportsAReadWithoutDataPointer) {
  Bench b;
  EXPECT_EQ(b.run(Rule::data_ptr, [](test::TestInitiator& i) {
    send(i, [](tlm::tlm_generic_payload& gp) { gp.set_data_ptr(nullptr); });
  }), 1u);
}

TEST(TlmChecker, ReportsDataLengthZero) {
  Bench b;
  EXPECT_EQ(b.run(Rule::data_length, [](test::TestInitiator& i) {
    send(i, [](tlm::tlm_generic_payload& gp) {
      gp.set_command(tlm::TLM_IGNORE_COMMAND);  // as the interpolator's old booking burst
      gp.set_data_length(0);
      gp.set_streaming_width(1);
    });
  }), 1u);
}

TEST(TlmChecker, ReportsStreamingWidthZero) {
  Bench b;
  EXPECT_EQ(b.run(Rule::streaming_width, [](test::TestInitiator& i) {
    send(i, [](tlm::tlm_generic_payload& gp) { gp.set_streaming_width(0); });
  }), 1u);
}

TEST(TlmChecker, ReportsByteEnablesWithoutLength) {
  Bench b;
  static unsigned char be[4] = {0xFF, 0xFF, 0xFF, 0xFF};
  EXPECT_EQ(b.run(Rule::byte_enables, [](test::TestInitiator& i) {
    send(i, [](tlm::tlm_generic_payload& gp) { gp.set_byte_enable_ptr(be); });
  }), 1u);
}

TEST(TlmChecker, ReportsAResponseStatusSetByTheInitiator) {
  Bench b;
  EXPECT_EQ(b.run(Rule::response_on_entry, [](test::TestInitiator& i) {
    send(i, [](tlm::tlm_generic_payload& gp) { gp.set_response_status(tlm::TLM_OK_RESPONSE); });
  }), 1u);
}

TEST(TlmChecker, ReportsAReusedPayloadThatKeepsTheDmiHint) {
  Bench b;
  EXPECT_EQ(b.run(Rule::dmi_allowed_on_entry, [](test::TestInitiator& i) {
    send(i, [](tlm::tlm_generic_payload& gp) { gp.set_dmi_allowed(true); });
  }), 1u);
}

TEST(TlmChecker, ReportsAWrappedNegativeDelayFromTheInitiator) {
  Bench b;
  EXPECT_EQ(b.run(Rule::negative_delay, [](test::TestInitiator& i) {
    sc_core::wait(100, SC_NS);
    // arrival - sc_time_stamp() with the arrival in the past: sc_time wraps.
    send(i, nullptr, sc_time(50, SC_NS) - sc_core::sc_time_stamp());
  }), 1u);
}

TEST(TlmChecker, ReportsAWrappedNegativeDelayFromTheTarget) {
  Bench b;
  b.target.on_b = [](tlm::tlm_generic_payload& gp, sc_time& d) {
    d = sc_time(50, SC_NS) - sc_core::sc_time_stamp();  // `end - now` with end in the past
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
  };
  EXPECT_EQ(b.run(Rule::negative_delay, [](test::TestInitiator& i) {
    sc_core::wait(100, SC_NS);
    send(i, nullptr);
  }), 1u);
}

TEST(TlmChecker, ReportsATargetThatLeavesTheResponseIncomplete) {
  Bench b;
  b.target.on_b = [](tlm::tlm_generic_payload&, sc_time&) {};
  EXPECT_EQ(b.run(Rule::response_set, [](test::TestInitiator& i) { send(i, nullptr); }), 1u);
}

TEST(TlmChecker, ReportsATargetThatChangesTheDataLength) {
  Bench b;
  b.target.on_b = [](tlm::tlm_generic_payload& gp, sc_time&) {
    gp.set_data_length(2);
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
  };
  EXPECT_EQ(b.run(Rule::attributes_changed, [](test::TestInitiator& i) { send(i, nullptr); }), 1u);
}

TEST(TlmChecker, ReportsATargetThatShrinksTheDelay) {
  Bench b;
  b.target.on_b = [](tlm::tlm_generic_payload& gp, sc_time& d) {
    d = sc_time(5, SC_NS);
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
  };
  EXPECT_EQ(b.run(Rule::delay_decreased, [](test::TestInitiator& i) { send(i, nullptr, sc_time(20, SC_NS)); }), 1u);
}

TEST(TlmChecker, ReportsAnIgnoreCommandThatMovesData) {
  Bench b;
  b.target.on_b = [](tlm::tlm_generic_payload& gp, sc_time&) {
    gp.get_data_ptr()[0] = 0xEE;  // treated as a read
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
  };
  EXPECT_EQ(b.run(Rule::ignore_touched_data, [](test::TestInitiator& i) {
    send(i, [](tlm::tlm_generic_payload& gp) { gp.set_command(tlm::TLM_IGNORE_COMMAND); });
  }), 1u);
}

TEST(TlmChecker, ReportsADeniedDmiRangeThatDoesNotContainTheAddress) {
  Bench b;
  b.target.on_dmi = [](tlm::tlm_generic_payload&, tlm::tlm_dmi& d) {
    d.set_start_address(0x100);
    d.set_end_address(0x1FF);
    return false;
  };
  EXPECT_EQ(b.run(Rule::dmi_range, [](test::TestInitiator& i) {
    tlm::tlm_dmi d;
    i.dmi(0x10, d);
  }), 1u);
}

TEST(TlmChecker, ReportsAGrantedDmiRangeThatDoesNotContainTheAddress) {
  Bench b;
  b.target.on_dmi = [&b](tlm::tlm_generic_payload&, tlm::tlm_dmi& d) {  // the whole memory, whatever is asked
    d.set_dmi_ptr(b.target.mem);
    d.set_start_address(0);
    d.set_end_address(63);
    d.allow_read();
    return true;
  };
  EXPECT_EQ(b.run(Rule::dmi_range, [](test::TestInitiator& i) {
    tlm::tlm_dmi d;
    i.dmi(0x1000, d);
  }), 1u);
}

TEST(TlmChecker, ReportsAGrantWithoutPointer) {
  Bench b;
  b.target.on_dmi = [](tlm::tlm_generic_payload&, tlm::tlm_dmi& d) {
    d.set_start_address(0);
    d.set_end_address(63);
    d.allow_read();
    return true;
  };
  EXPECT_EQ(b.run(Rule::dmi_grant, [](test::TestInitiator& i) {
    tlm::tlm_dmi d;
    i.dmi(0, d);
  }), 1u);
}

TEST(TlmChecker, ReportsAMovedDmiPointerUnlessTheRangeWasInvalidated) {
  Bench b;
  bool moved = false;
  b.target.on_dmi = [&](tlm::tlm_generic_payload&, tlm::tlm_dmi& d) {
    d.set_dmi_ptr(moved ? b.target.other : b.target.mem);
    d.set_start_address(0);
    d.set_end_address(63);
    d.allow_read();
    return true;
  };
  EXPECT_EQ(b.run(Rule::dmi_not_invalidated, [&](test::TestInitiator& i) {
    tlm::tlm_dmi d;
    i.dmi(0, d);
    moved = true;
    i.dmi(0, d);  // reported: a new pointer, no invalidation
    b.target.socket->invalidate_direct_mem_ptr(0, 63);
    moved = false;
    i.dmi(0, d);  // fine: invalidated first
  }), 1u);
  ASSERT_EQ(b.init.invalidated.size(), 1u) << "the invalidation passes through to the initiator";
  EXPECT_EQ(b.init.invalidated[0], std::make_pair(sc_dt::uint64(0), sc_dt::uint64(63)));
}

TEST(TlmChecker, ReportsAnInvalidationWithStartAfterEnd) {
  Bench b;
  EXPECT_EQ(b.run(Rule::invalidate_range, [&](test::TestInitiator&) {
    b.target.socket->invalidate_direct_mem_ptr(64, 63);
  }), 1u);
}

TEST(TlmChecker, ReportsADebugTransportThatChangesTheDataLength) {
  Bench b;
  b.target.on_dbg = [](tlm::tlm_generic_payload& gp) {
    gp.set_data_length(2);  // as the router clipping in place
    return 2u;
  };
  EXPECT_EQ(b.run(Rule::attributes_changed, [](test::TestInitiator& i) {
    unsigned char buf[4];
    i.debug(tlm::TLM_READ_COMMAND, 0, buf, 4);
  }), 1u);
}

TEST(TlmChecker, ReportsADebugCountBeyondTheDataLength) {
  Bench b;
  b.target.on_dbg = [](tlm::tlm_generic_payload& gp) { return gp.get_data_length() + 1; };
  EXPECT_EQ(b.run(Rule::debug_count, [](test::TestInitiator& i) {
    unsigned char buf[4];
    i.debug(tlm::TLM_READ_COMMAND, 0, buf, 4);
  }), 1u);
}

TEST(TlmChecker, ReportsADebugIgnoreTreatedAsRead) {
  Bench b;
  b.target.on_dbg = [](tlm::tlm_generic_payload& gp) {
    std::fill(gp.get_data_ptr(), gp.get_data_ptr() + gp.get_data_length(), 0x55);
    return gp.get_data_length();
  };
  EXPECT_EQ(b.run(Rule::ignore_touched_data, [](test::TestInitiator& i) {
    unsigned char buf[4] = {};
    i.debug(tlm::TLM_IGNORE_COMMAND, 0, buf, 4);
  }), 1u);
}

// Without the test's display-only action, a report is an error that stops the run: a
// checked simulation fails on its first protocol violation.
TEST(TlmChecker, AReportStopsTheRunByDefault) {
  test::TestInitiator init{"init"};
  TlmChecker check{"check"};
  ScriptedTarget target{"target"};
  init.socket.bind(check.in);
  check.out.bind(target.socket);
  target.on_b = [](tlm::tlm_generic_payload&, sc_time&) {};
  init.body = [](test::TestInitiator& i) { send(i, nullptr); };
  EXPECT_THROW(sc_core::sc_start(), sc_core::sc_report);
  EXPECT_EQ(check.violations(Rule::response_set), 1u);
}

}  // namespace
}  // namespace lensvp
