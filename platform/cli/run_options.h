// The options of `lensvp run` (cmd_run.cpp) that are not a board's parameters.
#pragma once

#include <cstdint>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace lensvp::cli {

// Views inside a run (issue #11; cli/inside_run.h).
struct InsideRunOptions {
  std::string series, frame_series, series_frames, timeline, vcd, trace_window;
  std::string itrace, coverage;  // rv32 image: instruction trace, lcov coverage
  double trace_max_mb = 1024;  // --trace-max-mb: the most --timeline and --vcd each write
  bool quality = false;
};

// What `lensvp run` takes beyond the board's parameters (those are a params::ParamSet): the
// run's outputs, debugging and the views inside it.
struct RunOptions {
  std::string platform = "rc100";
  std::string board = "9x6";  // the chessboard WxH whose straightness the last frame is measured for
  std::string board_file;     // --board FILE, when it named a board file
  std::string out, stats, config, diagram, trace_bus;
  int frames = 60;                // run.frames, for the progress bar
  int gdb = -1;                   // GDB stub port (-1: none)
  // Firmware tests (README "Firmware tests and verdicts"): the console, what ends the run.
  std::string console, console_in, fail_on_trap;  // fail_on_trap: "", "unhandled" or "any"
  bool fail_on_error = false, require_verdict = false;
  double fail_on_hang_ms = 0;  // 0: off
  bool force = false, quiet = false, verbose = false;
  int max_warnings = -1;  // model warnings printed at most (-1: 10, 0 with --quiet)
  InsideRunOptions inside;  // --series, --frame-series, --quality, --timeline and their bounds
};



inline std::string hex64(std::uint64_t v) {
  std::ostringstream s;
  s << std::hex << std::setw(16) << std::setfill('0') << v;
  return s.str();
}

}  // namespace lensvp::cli
