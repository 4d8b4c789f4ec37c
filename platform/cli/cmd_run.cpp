// lensvp run: any board of the registry, simulated.  The board's parameters come, in this
// order (a later source wins), from their defaults, a board file (--board FILE), a
// calibration file (--config: the lens), `--set PATH=VALUE` and the options that are their
// aliases (--k, --interp, ...); the board elaborates from the resolved set, and --stats
// carries that set, the board's own keys and every model's published counters.
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>

#include "board/board_registry.h"
#include "cli/board_options.h"
#include "cli/calib_options.h"
#include "cli/checked_options.h"
#include "cli/commands.h"
#include "cli/inside_run.h"
#include "cli/run_common.h"
#include "cli/run_options.h"

namespace lensvp::cli {

namespace {

int run_board(const platform::BoardInfo& info, const params::ParamSet& set, const RunOptions& o) {
  platform::RunContext run;
  run.out_dir = prepare_run_outputs(o);
  run.gdb_port = o.gdb;
  run.trace_bus = o.trace_bus;
  run.console = o.console;
  run.console_in = o.console_in;
  run.fail_on_trap = o.fail_on_trap;
  run.fail_on_error = o.fail_on_error;
  run.require_verdict = o.require_verdict;
  run.fail_on_hang_ms = o.fail_on_hang_ms;
  if (o.gdb >= 0 && !o.diagram.empty())
    throw UsageError("--gdb and --diagram: --diagram draws the board without simulating, there is nothing to debug");
  InsideRun inside(o.inside);
  std::unique_ptr<platform::Board> board;
  try {
    board = platform::make_board(info, set, run);
    inside.attach(board->view());
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (write_board_diagram(o, board->module(), board->clock_domains())) return 0;
  tlm::tlm_global_quantum::instance().set(board->quantum());
  const double wall = simulate(o, board->on_frame_done());
  try {
    board->finish();
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());  // (it names the option)
  }
  const std::optional<platform::RunEnd> end = board->run_end();

  const platform::BoardView view = board->view();
  nlohmann::json j;
  j["platform"] = info.name;
  const int good = add_frame_stats(j, view.display->frames(), *view.store,
                                   view.core_clock.cycles_in(sc_core::sc_time_stamp()), view.width, view.height, wall,
                                   view.line_period * double(view.lines_per_frame));
  board->report(j);
  j["params"] = set.to_json();
  j["counters"] = platform::published_counters(board->module());
  if (straightness_wanted(o)) j["straightness"] = frame_straightness_json(view.display->last_image(), o.board);
  inside.finish(j);
  if (end) {
    j["verdict"] = end->detail;
    j["verdict"]["result"] = end->result;
    j["verdict"]["exit_status"] = end->exit_status;
    j["verdict"]["line"] = end->line;
  } else {
    j["verdict"] = nullptr;
  }
  write_stats(o, j);
  if (!o.quiet) {
    std::cout << std::fixed << std::setprecision(2) << interrupted_line() << info.name << ": "
              << j["output_frames"].get<std::size_t>() << " output frames in " << j["sim_time_s"].get<double>() * 1e3
              << " ms simulated (" << wall << " s wall, " << j["sim_frames_per_wall_s"].get<double>() << " frames/s, "
              << j["sim_mpix_per_s"].get<double>() << " Mpix/s)\n"
              << "  input  " << j["input_frames"].get<std::uint64_t>() << " frames (" << j["input_fps"].get<double>()
              << " fps), " << j["dropped_input_frames"].get<std::uint64_t>() << " dropped; swap "
              << j["swap"].get<std::string>() << "\n"
              << "  output " << good << " frames without underrun (" << j["output_fps"].get<double>() << " fps of "
              << j["dac_fps"].get<double>() << "), underruns " << j["underruns"].get<std::uint64_t>() << ", torn "
              << j["torn_frames"].get<int>() << "\n";
    board->summary(std::cout, j);
    std::cout << straightness_line(j.value("straightness", nlohmann::json()), "the last frame");
    board->summary_tail(std::cout, j);
    if (end && end->exit_status == 0) std::cout << "  verdict: " << end->line << "\n";
  }
  // A failure's line goes to stderr whatever --quiet says: it is what a CI log must show.
  if (end && end->exit_status != 0) std::cerr << "lensvp run: " << end->line << "\n";
  if (run_interrupted()) return 128 + run_interrupted();
  return end ? end->exit_status : 0;
}

}  // namespace

Runner add_run_command(CLI::App& app, int argc, char** argv) {
  auto* cmd = app.add_subcommand("run", "simulate a whole platform");
  auto o = std::make_shared<RunOptions>();
  auto board = std::make_shared<BoardOptions>(*cmd, argc, argv, true);
  cmd->add_option("--out", o->out, "directory for the displayed frames (PNG)");
  cmd->add_option("--stats", o->stats, "write the figures as one JSON object to this file");
  cmd->add_option("--gdb", o->gdb, "rv32 image: GDB stub on 127.0.0.1:PORT (0: any free port); waits for gdb-multiarch")
      ->check(range(0, 65535));
  cmd->add_option("--trace-bus", o->trace_bus, "log the firmware's bus accesses with simulated times to FILE ('-': stderr)");
  cmd->add_option("--diagram", o->diagram,
                  "write the board as elaborated (modules, socket bindings, address map, clocks, interrupt lines) "
                  "to FILE.dot or FILE.svg (Graphviz), then stop without simulating");
  cmd->add_option("--console", o->console,
                  "rv32 image: the UART's output to FILE as sent (default: stdout, each line prefixed 'console| ')");
  cmd->add_option("--console-in", o->console_in, "rv32 image: the UART's input, read from FILE (at most 1 MiB)");
  cmd->add_option("--fail-on-trap", o->fail_on_trap,
                  "rv32 image: an exception the firmware does not handle ends the run, exit 4 ('any': every exception)")
      ->expected(0, 1)
      ->default_str("unhandled")
      ->check(one_of({"unhandled", "any"}));
  cmd->add_flag("--fail-on-error", o->fail_on_error,
                "a STATUS.ERR_* bit set, or a correction unit that never ran, ends the run, exit 5");
  cmd->add_option("--fail-on-hang", o->fail_on_hang_ms,
                  "rv32 image: the core awake (no wfi) for MS of simulated time - a loop, an interrupt storm - ends "
                  "the run, exit 7 (alone: 100)")
      ->expected(0, 1)
      ->default_str("100")
      ->check(range(0.001, 1e6));
  cmd->add_flag("--require-verdict", o->require_verdict,
                "rv32 image: a run that ends without the firmware's PASS or FAIL (test finisher) exits 6");
  add_inside_run_options(*cmd, o->inside);
  cmd->add_flag("--force", o->force,
                "overwrite existing --stats / --out / --diagram / --series / --frame-series / --timeline / --vcd files");
  cmd->add_flag("--quiet", o->quiet, "no summary, no progress bar (and no model warnings unless --max-warnings)");
  cmd->add_flag("--verbose", o->verbose, "each model warning or error also names its source file and line (for the model's developers)");
  cmd->add_option("--max-warnings", o->max_warnings, "print at most N model warnings such as underruns (default 10; 0 with --quiet)")
      ->check(range(0, 1000000));
  return [o, cmd, board] {
    const platform::BoardInfo& info = board->board();
    const params::ParamSet set = board->resolve();
    o->platform = info.name;
    o->frames = int(set.integer("run.frames"));
    o->board_file = board->board_file();
    o->config = board->config();
    o->board = board->chessboard();
    board_option(o->board);
    check_run_outputs(*o, *cmd, set);
    limit_warnings(*o);
    // One simulation a process: OpenCV's worker threads (the last frame's chessboard search)
    // cost more CPU spinning than they save (measured: 190 -> 120 ms CPU for 10 rc100 frames).
    cv::setNumThreads(1);
    // The boards stop themselves after their frames; the kernel's "stopped by user" says nothing.
    sc_core::sc_report_handler::set_actions("/OSCI/SystemC", sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
    return run_board(info, set, *o);
  };
}

}  // namespace lensvp::cli
