// The options of `lensvp run`, shared by the runners of the boards (cmd_run.cpp: rc100,
// cmd_run_hd720.cpp: hd720).
#pragma once

#include <cstdint>
#include <iomanip>
#include <sstream>
#include <string>

namespace lensvp::cli {

// Views inside a run (issue #11; cli/inside_run.h).
struct InsideRunOptions {
  std::string series, frame_series, series_frames, timeline, vcd, trace_window;
  bool quality = false;
};

struct RunOptions {
  std::string platform = "rc100", input, centre, interp = "cache1", swap = "immediate", out, stats, norm = "corner";
  int frames = 60;
  int input_ahead = 0;  // video frames decoded ahead on a worker thread (0: in the simulation thread); the CLI's default: models::kDefaultInputAhead
  double k = 0.3, clock_mhz = 25.175;
  bool force = false, quiet = false;
  int max_warnings = -1;  // model warnings printed at most (-1: 10, 0 with --quiet)
  bool firmware = false;  // boot with the firmware on a CPU model
  std::string firmware_image;  // "": the image the build made; "host": the host-compiled firmware; else an ELF
  bool fw_config_given = false;  // a lens/board option was given: the image boots with the run's configuration
  int gdb = -1;                  // GDB stub port (-1: none)
  double cpu_mhz = 50.0;         // the RV32 core's clock
  std::string keys, trace_bus;
  double k_step = 0.05;
  std::string config, board = "9x6";  // calibration file; chessboard whose straightness is measured
  // hd720
  int fps = 0;           // 50 | 60 (0: not given; hd720 runs 50)
  std::string mesh;      // mesh file instead of the barrel model
  int line_buffer = 31;  // line-buffer depth, lines
  int taps = 7, phases = 16;  // FIR bank
  std::string multipliers;    // V,H or N: FIR multipliers per channel (empty: one a tap)
  int channels = 3;           // the unit: 3 (RGB) or 1 (grey)
  std::string window = "lanczos";
  int output_fifo = -1;  // pixels between the unit and the display (-1: the board's default)
  std::string diagram;   // --diagram FILE.dot|FILE.svg: draw the elaborated board instead of simulating
  bool k_given = false, clock_given = false;  // (the boards' defaults differ)
  InsideRunOptions inside;  // --series, --frame-series, --quality, --timeline and their bounds
};

int run_hd720(const RunOptions& o);

inline std::string hex64(std::uint64_t v) {
  std::ostringstream s;
  s << std::hex << std::setw(16) << std::setfill('0') << v;
  return s.str();
}

}  // namespace lensvp::cli
