// main() for GoogleTest binaries that use SystemC: libsystemc supplies main() and calls
// sc_main(), so the tests run from here instead of gtest_main.
//
// SystemC elaborates once per process: a test that builds modules and calls sc_start() must
// run in its own process.  ctest does that (gtest_discover_tests makes one entry per test);
// run such a binary directly with --gtest_filter=Suite.Test, one test at a time.
#include <gtest/gtest.h>
#include <systemc>

int sc_main(int argc, char* argv[]) {
  ::testing::InitGoogleTest(&argc, argv);
  // Model warnings go to the log, not to stderr noise; errors still throw.
  sc_core::sc_report_handler::set_actions(sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
  return RUN_ALL_TESTS();
}
