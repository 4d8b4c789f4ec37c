// `lensvp run`'s views inside a run (issue #11): the per-line and per-frame time series
// (--series, --frame-series, bounded by --series-frames), the quality of every displayed frame
// against the float reference (--quality), and the transaction timeline in the Chrome/Perfetto
// trace-event format (--timeline, bounded by --trace-window).  Attached to a board through its
// models' probe callbacks before the simulation starts; with none of the options given nothing
// is attached (the models test one empty std::function a line or a burst).
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/firmware_views.h"
#include "cli/run_options.h"
#include "run_trace/frame_quality.h"
#include "run_trace/series.h"
#include "run_trace/signal_trace.h"
#include "run_trace/trace_events.h"

namespace lensvp::models {
class FrameStore;
class DisplayFrames;
}  // namespace lensvp::models

namespace lensvp::platform {
struct BoardView;
struct CpuProbes;
}  // namespace lensvp::platform

namespace lensvp::cli {

void add_inside_run_options(CLI::App& cmd, InsideRunOptions& o);

class InsideRun {
 public:
  // Default bounds (README): the series' first 600 output frames, the timeline's first 4.
  static constexpr int kDefaultSeriesFrames = 600, kDefaultTraceFrames = 4;

  // Checks the options (bad values, existing files without --force: UsageError).
  explicit InsideRun(const InsideRunOptions& o);
  ~InsideRun();
  bool any() const {
    return !o_.series.empty() || !o_.frame_series.empty() || !o_.timeline.empty() || !o_.vcd.empty() || o_.quality ||
           !o_.itrace.empty() || !o_.coverage.empty();
  }

  // Attaches the views to the board's probes (nothing when none is asked for).
  void attach(const platform::BoardView& b);
  // Closes the files; adds `quality` (with --quality / --frame-series) and `traces` to the stats.
  void finish(nlohmann::json& stats);

 private:
  struct Line;  // the board's view, set by attach
  // The probes on the frame store (bursts, complete input frames) and the display (lines, frames).
  void hook(models::FrameStore& store, models::DisplayFrames& display);
  // The timeline's and the VCD's window in simulated time (frames converted with frame_start).
  trace::TraceWindow trace_window() const;
  // The VCD's traced values common to both boards, and the firmware's tracks and signals.
  void add_common_signals(bool fifo);
  void post_sync(int frame);
  void post_fifo_fill();
  void hook_firmware(const platform::CpuProbes& cpu);
  InsideRunOptions o_;
  trace::TraceWindow series_window_;
  std::optional<trace::TraceWindow> trace_window_;  // with --trace-window; else frames 0..kDefaultTraceFrames-1
  std::unique_ptr<trace::CsvTable> lines_, frames_;
  std::unique_ptr<trace::TraceEvents> timeline_;
  std::unique_ptr<trace::SignalTrace> vcd_;
  std::string vcd_path_;
  std::unique_ptr<trace::QualityMeter> quality_;
  std::string quality_note_;
  std::unique_ptr<Line> view_;
  std::unique_ptr<FirmwareViews> firmware_;  // --itrace, --coverage
};

}  // namespace lensvp::cli
