// What every board offers `lensvp run`, whatever is inside it: its parameters (a ParamTree
// composed from its models' declarations), elaboration from one resolved ParamSet, its
// clocks for the diagram, its probes for the views inside a run (BoardView), and its stats
// and summary.  The registry (board_registry.h) lists the boards by name; adding a board is
// one entry there, nothing in the command line.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <systemc>

#include "common/clock.h"
#include "common/params.h"
#include "common/probe.h"
#include "common/raster_timing.h"
#include "core/mapping.h"
#include "diagram/board_diagram.h"

namespace lensvp::models {
class FrameStore;
class DisplayFrames;
class OutputFifo;
struct DisplayedFrame;
}  // namespace lensvp::models

namespace lensvp::rv32 {
class Core;
struct ElfImage;
}  // namespace lensvp::rv32

namespace lensvp::platform {

// What a run asks of a board that is not part of its design (and so not a parameter): where
// displayed frames go, a debugger, a bus log.
struct RunContext {
  std::string out_dir;    // PNG per displayed frame when set
  int gdb_port = -1;      // firmware image: GDB stub on 127.0.0.1:port (0: any free port)
  std::string trace_bus;  // firmware: log every bus access here ("-": stderr)
  // Firmware tests (platform/cli/README.md, "Firmware verdicts"):
  std::string console;      // firmware image: the UART's output to this file ("": stdout, prefixed)
  std::string console_in;   // firmware image: the UART's input from this file
  std::string fail_on_trap;  // "" (off), "unhandled" or "any": an exception ends the run
  bool fail_on_error = false;    // a STATUS.ERR_* bit, or the unit never ran, ends the run
  bool require_verdict = false;  // a run without the firmware's pass/fail is a failure
  double fail_on_hang_ms = 0;    // the core awake (no wfi) this long ends the run (0: never)
  bool any_firmware_test_option() const {
    return !console.empty() || !console_in.empty() || !fail_on_trap.empty() || fail_on_error || require_verdict ||
           fail_on_hang_ms > 0;
  }
};

// Exit statuses of `lensvp run` beyond 0 (done, or the firmware's PASS), 2 (bad input) and
// 128 + signal (interrupted).
constexpr int kExitFirmwareFail = 3;  // the firmware wrote FAIL to the test finisher
constexpr int kExitTrap = 4;          // --fail-on-trap
constexpr int kExitHwError = 5;       // --fail-on-error
constexpr int kExitNoVerdict = 6;     // --require-verdict: the run ended without PASS or FAIL
constexpr int kExitHang = 7;          // --fail-on-hang: the core did not sleep for that long
constexpr int kExitWatchdog = 8;      // the firmware's watchdog expired

// How a firmware run ended, when the firmware's verdict or a --fail-on-* ended it.
struct RunEnd {
  std::string result;  // "pass", "fail", "trap", "error", "no_verdict" (--stats verdict.result)
  int exit_status = 0;
  std::string line;    // one line: what, where (pc, symbol), when
  nlohmann::json detail = nlohmann::json::object();  // the rest of --stats "verdict"
};

// A CPU's activity, for the timeline and the VCD (boards with firmware).
struct CpuProbes {
  std::string track;  // "firmware CPU (RV32 core)"
  // A device access: when it began and ended, write or read, address, value.
  models::Probe<sc_core::sc_time, sc_core::sc_time, bool, std::uint32_t, std::uint32_t>* access = nullptr;
  // Running (true: woken, or the boot) or asleep, and when.
  models::Probe<bool, sc_core::sc_time>* state = nullptr;
  const sc_core::sc_signal<bool, sc_core::SC_MANY_WRITERS>* irq = nullptr;  // the interrupt line
  // The rv32 image's core (its on_retire hook: --itrace, --coverage), image and clock; null for
  // the host-compiled firmware.
  rv32::Core* core = nullptr;
  const rv32::ElfImage* image = nullptr;
  models::Clock cpu_clock;
  std::uint32_t ram_base = 0, ram_size = 0;  // the core's RAM (what coverage counts over)
};

// What the views inside a run (--series, --timeline, --vcd, --quality) see of a board.
struct BoardView {
  std::string name;
  models::FrameStore* store = nullptr;
  models::DisplayFrames* display = nullptr;
  models::Clock core_clock;
  int width = 0, height = 0;
  // The display raster: lines a frame, vsync lines, line period, hsync from the line's start.
  int lines_per_frame = 0, vsync_lines = 0;
  sc_core::sc_time line_period, pixel_period, hsync_begin, hsync_len;
  std::function<sc_core::sc_time(int)> frame_start;
  // Cumulative counters: frame-store reads for the displayed pixels, displayed pixels.
  std::function<std::uint64_t()> reads, pixels;
  std::function<std::uint64_t()> three_point;  // when the unit has them (rc100)
  std::function<int()> buffer_rows;            // when the unit has a line buffer (hd720)
  std::function<int()> fifo_fill;              // with an output FIFO
  models::OutputFifo* output_fifo = nullptr;   // the same (the run traces' per-line fill range)
  std::function<std::uint64_t()> dropped;      // input frames dropped
  std::function<std::int64_t()> irq_status;    // the interrupt status register, if any
  std::function<bool()> irq_pending;           // status & mask != 0
  // Timeline track names: the frame-store writer and reader, the display.
  std::string source_track, unit_track, display_track;
  // --quality: the exact mapping the frames are measured against (none: a mesh file).
  std::optional<core::CorrectionConfig> exact_lens;
  bool grey = false;
  std::string no_reference_note;
  // The k the mapping runs with from the next frame (firmware key presses step it).
  models::Probe<double>* k_latched = nullptr;
  std::optional<CpuProbes> cpu;
};

// A view's store, display, clock, size and display raster.
inline BoardView board_view(const std::string& name, models::FrameStore& store, models::DisplayFrames& display,
                            const models::Clock& core_clock, const models::RasterTiming& raster) {
  BoardView v;
  v.name = name;
  v.store = &store;
  v.display = &display;
  v.core_clock = core_clock;
  v.width = raster.h_active, v.height = raster.v_active;
  v.lines_per_frame = raster.v_total(), v.vsync_lines = raster.v_sync;
  v.line_period = raster.line_period();
  v.pixel_period = raster.pixel_clock.period();
  v.hsync_begin = raster.pixel_clock.cycles(std::uint64_t(raster.h_front));
  v.hsync_len = raster.pixel_clock.cycles(std::uint64_t(raster.h_sync));
  v.frame_start = [raster](int f) { return raster.frame_start(f); };
  return v;
}

class Board {
 public:
  virtual ~Board() = default;
  virtual sc_core::sc_module& module() = 0;
  virtual std::vector<ClockDomain> clock_domains() const = 0;
  // The temporal-decoupling quantum: one display line of lead at most.
  virtual sc_core::sc_time quantum() const = 0;
  // Called after each output frame (the run's progress and its stop at a frame boundary).
  virtual models::Probe<int>& on_frame_done() = 0;
  virtual BoardView view() = 0;
  // After the simulation: files the board writes whole (--trace-bus).  std::runtime_error
  // when one cannot be written.
  virtual void finish() {}
  // The board's keys of --stats (README lists them), given the frame figures already in `j`.
  virtual void report(nlohmann::json& j) const = 0;
  // The summary's lines after the first three (frames, input, output), from the stats; then,
  // after the measures of the last frame (straightness), the tail (the firmware's lines).
  virtual void summary(std::ostream& os, const nlohmann::json& j) const = 0;
  virtual void summary_tail(std::ostream&, const nlohmann::json&) const {}
  // After the simulation (boards with firmware): the verdict, if the run has one.
  virtual std::optional<RunEnd> run_end() const { return std::nullopt; }
};

// The board's models' counters and resources: every models::Published in the hierarchy
// under `top`, by its name below it ("pipeline", "interp", "regs").
nlohmann::json published_counters(const sc_core::sc_module& top);

}  // namespace lensvp::platform
