// What every board's `lensvp run` does alike: check the outputs before simulating, run the
// simulation with a progress bar, and the stats both boards report the same way.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/probe.h"
#include "cli/run_options.h"
#include "common/params.h"
#include "common/display_frames.h"
#include "diagram/board_diagram.h"
#include "frame_store/frame_store.h"
#include "output_fifo/display_path.h"
#include "output_fifo/output_fifo.h"
#include "video_decoder/frame_source.h"

namespace lensvp::cli {


// Every output of `lensvp run` checked before any work (cli/outputs.h): --stats,
// --trace-bus, --out (and none of them naming an input).  A new output option: add it here.
void check_run_outputs(const RunOptions& o, const CLI::App& cmd, const params::ParamSet& set);
// The --out directory (empty when not asked for; simulate() creates it).
std::string prepare_run_outputs(const RunOptions& o);

// Creates the --out directory, then runs the elaborated board to its end, drawing a progress
// bar on a terminal from the board's frame-done callback (which this sets); returns the
// wall-clock seconds.  SIGINT / SIGTERM stop it at the next frame boundary (a second one
// exits at once); run_interrupted() then gives the signal.
double simulate(const RunOptions& o, models::Probe<int>& on_frame_done);
int run_interrupted();
// "interrupted by SIGINT: ..." (a summary's first line), or "" when not interrupted.
std::string interrupted_line();

// Keys from the displayed frames and the frame store, as README lists them: output_frames,
// output_fps, torn_frames, output_checksums, output_sources, bank_utilisation, bank_conflicts,
// sim_time_s, sim_wall_s, sim_mpix_per_s, sim_frames_per_wall_s.  Returns the frames shown
// without an underrun.  output_fps: those frames per second of their frame periods.
int add_frame_stats(nlohmann::json& j, const std::vector<models::DisplayedFrame>& frames,
                    const models::FrameStore& store, std::uint64_t elapsed_cycles, int width, int height, double wall_s,
                    const sc_core::sc_time& frame_period);


// --max-warnings: prints at most that many of the models' warnings (SC_REPORT_WARNING; default
// 10, none with --quiet), and says how many it held back.
void limit_warnings(const RunOptions& o);
// --verbose: each model report also says where in the source it was raised (SystemC's file and
// line), for a model's developer; off, a report is one line without them.
bool report_sources_shown();

// --diagram FILE: when asked for, finishes elaborating the board (a zero-time start, nothing
// simulated), writes its diagram and returns true; the run then ends there.
bool write_board_diagram(const RunOptions& o, const sc_core::sc_module& board, const std::vector<platform::ClockDomain>& clocks);

// The last frame's chessboard search (up to ~20 ms when there is no board) only when its result
// is shown: in the summary or in --stats.
inline bool straightness_wanted(const RunOptions& o) { return !o.quiet || !o.stats.empty(); }
// --stats FILE, when asked for (whole or not at all); adds "interrupted": true after a signal.
void write_stats(const RunOptions& o, nlohmann::json& j);

}  // namespace lensvp::cli
