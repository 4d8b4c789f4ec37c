#include "cli/run_common.h"
#include "rv32_cpu/gdb_stub.h"

#include <chrono>
#include <ctime>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <systemc>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/commands.h"
#include "common/report_limit.h"
#include "cli/version.h"
#include "cli/inside_run.h"
#include "cli/outputs.h"
#include "fileio/safe_file.h"

namespace lensvp::cli {

namespace {
int g_max_warnings = 10, g_shown = 0, g_held = 0;
bool g_report_sources = false;
sc_core::sc_report_handler_proc g_next_handler = nullptr;

void limited_handler(const sc_core::sc_report& rep, const sc_core::sc_actions& actions) {
  sc_core::sc_actions a = actions;
  // (the firmware's verdict, lensvp/firmware, and a model's count of what it held back are shown
  // whatever the limit: even with --quiet)
  if (rep.get_severity() == sc_core::SC_WARNING && (a & sc_core::SC_DISPLAY) &&
      std::strcmp(rep.get_msg_type(), "lensvp/firmware") != 0 &&
      std::strcmp(rep.get_msg_type(), models::kReportCountId) != 0) {
    if (g_shown < g_max_warnings) ++g_shown;
    else a &= ~sc_core::sc_actions(sc_core::SC_DISPLAY), ++g_held;
  }
  g_next_handler(rep, a);
}
}  // namespace

bool report_sources_shown() { return g_report_sources; }

void limit_warnings(const RunOptions& o) {
  g_report_sources = o.verbose;
  g_max_warnings = o.max_warnings >= 0 ? o.max_warnings : (o.quiet ? 0 : 10);
  // The models report as many of a kind as asked for (their own limit otherwise: 10).
  if (o.max_warnings > 0) models::set_max_reports_of_a_kind(o.max_warnings);
  g_next_handler = sc_core::sc_report_handler::set_handler(limited_handler);
  if (!g_next_handler) g_next_handler = sc_core::sc_report_handler::default_handler;
  std::atexit([] {
    if (g_held && g_max_warnings > 0) std::cerr << "lensvp run: " << g_held << " more warning(s) not shown (--max-warnings)\n";
  });
}

void check_run_outputs(const RunOptions& o, const CLI::App& cmd, const params::ParamSet& set) {
  OutputPaths out(o.force);
  const auto given = [&](const char* name) { return cmd.get_option(name)->count() > 0; };
  // Every file a parameter names is an input (the built-in pattern "@pattern" is none).
  for (const auto& p : set.tree().all()) {
    const std::string& v = set.text(p.path);
    if (!p.is_path || v.empty() || v[0] == '@') continue;
    if (p.path == "firmware.image" && set.text("firmware.mode") != "image") continue;
    out.input(p.flag.empty() ? p.path : p.flag, v);
  }
  if (given("--config")) out.input("--config", o.config);
  if (!o.board_file.empty()) out.input("--board", o.board_file);
  if (given("--stats")) out.file("--stats", o.stats);
  if (given("--trace-bus") && o.trace_bus != "-") out.file("--trace-bus", o.trace_bus);
  if (given("--console-in")) out.input("--console-in", o.console_in);
  if (given("--console")) out.file("--console", o.console);
  if (given("--diagram")) {
    try {
      platform::check_diagram_path(o.diagram);
    } catch (const std::runtime_error& e) {
      throw UsageError(e.what());
    }
    out.file("--diagram", o.diagram);
  }
  if (given("--series")) out.file("--series", o.inside.series);
  if (given("--frame-series")) out.file("--frame-series", o.inside.frame_series);
  if (given("--timeline")) out.file("--timeline", o.inside.timeline);
  if (given("--vcd")) {
    // SystemC adds ".vcd": a device or FIFO named without it would get a new file beside it
    // (--vcd /dev/full made /dev/full.vcd and exited 0).
    const std::string& v = o.inside.vcd;
    struct stat st;
    if (trace::vcd_path(v) != v && ::stat(v.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode))
      throw UsageError("--vcd '" + v + "': is a device or FIFO, and the VCD would go to a new file '" + v +
                       ".vcd' beside it (SystemC adds .vcd): name a device by a path ending in .vcd (a link to it)");
    out.file("--vcd", trace::vcd_path(v));  // (the file --vcd FILE writes)
  }
  if (given("--itrace")) out.file("--itrace", o.inside.itrace);
  if (given("--coverage")) out.file("--coverage", o.inside.coverage);
  if (given("--out")) out.directory("--out", o.out, "frame_00000.png");
}

std::string prepare_run_outputs(const RunOptions& o) { return o.out; }

namespace {
// SIGINT / SIGTERM during a run: the first asks for a stop at the next frame boundary, a
// second one exits at once (removing a half-written temporary file).
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int sig) {
  if (g_signal) {
    fileio::remove_pending_temporary();
    _exit(128 + sig);
  }
  g_signal = sig;
}
}  // namespace

// The simulation thread's CPU time in sc_start (what the model cost, whatever else the
// machine or the decode worker did meanwhile).
namespace {
double g_sim_thread_cpu_s = 0;
}  // namespace

// gdb's kill (k, vKill) ends a run as SIGINT does: interrupted, exit 130.
int run_interrupted() { return g_signal ? g_signal : rv32::GdbStub::killed() ? SIGINT : 0; }

std::string interrupted_line() {
  if (!run_interrupted()) return "";
  if (!g_signal) return "interrupted: gdb killed the run (the figures below are for the frames done)\n";
  return std::string("interrupted by ") + (g_signal == SIGINT ? "SIGINT" : "SIGTERM") +
         ": stopped at a frame boundary (the figures below are for the frames done)\n";
}

bool write_board_diagram(const RunOptions& o, const sc_core::sc_module& board,
                         const std::vector<platform::ClockDomain>& clocks) {
  if (o.diagram.empty()) return false;
  sc_core::sc_start(sc_core::SC_ZERO_TIME);  // completes the bindings; no simulated time passes
  const platform::BoardDiagram d = platform::draw_board(board, clocks);
  if (!d.unresolved.empty())
    throw std::runtime_error("--diagram: the target of " + d.unresolved.front() + " was not found among the board's sockets");
  try {
    platform::write_diagram(o.diagram, d.dot);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  if (!o.quiet)
    std::cout << board.name() << ": " << d.modules.size() << " modules, " << d.edges.size() << " bindings -> "
              << o.diagram << "\n";
  return true;
}

double simulate(const RunOptions& o, models::Probe<int>& on_frame_done) {
  // The --out directory, now that the board (and its input) is good.
  if (!o.out.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.out, ec);
    if (ec) throw UsageError("--out '" + o.out + "': cannot create the directory: " + ec.message());
  }
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  rv32::GdbStub::watch_stop_flag(&g_signal);  // (its wait for a client ends on a signal too)
  const bool progress = !o.quiet && o.frames >= 30 && isatty(STDERR_FILENO);
  on_frame_done.attach([&o, progress](int f) {
    if (g_signal) sc_core::sc_stop();  // a frame boundary: stop here, the frames so far are whole
    if (!progress) return;
    const int done = f + 1, bar = 30 * done / o.frames;
    std::cerr << "\r[" << std::string(std::size_t(bar), '#') << std::string(std::size_t(30 - bar), '.') << "] " << done
              << "/" << o.frames << " frames" << std::flush;
  });
  const auto wall0 = std::chrono::steady_clock::now();
  timespec cpu0{}, cpu1{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu0);
  sc_core::sc_start();
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu1);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  g_sim_thread_cpu_s = double(cpu1.tv_sec - cpu0.tv_sec) + 1e-9 * double(cpu1.tv_nsec - cpu0.tv_nsec);
  if (progress) std::cerr << "\n";
  return wall;
}

int add_frame_stats(nlohmann::json& j, const std::vector<models::DisplayedFrame>& frames,
                    const models::FrameStore& store, std::uint64_t elapsed_cycles, int width, int height, double wall_s,
                    const sc_core::sc_time& frame_period) {
  const double sim_s = sc_core::sc_time_stamp().to_seconds();
  int good = 0, torn = 0;
  nlohmann::json sums = nlohmann::json::array(), sources = nlohmann::json::array();
  for (const auto& f : frames) {
    good += f.underruns == 0, torn += f.torn;
    sums.push_back(hex64(f.checksum)), sources.push_back(f.source_frame);
  }
  j["sim_time_s"] = sim_s;
  j["output_frames"] = frames.size();
  // Over the frames' whole periods: simulated time ends at the last frame's last pixel, before
  // its blanking (good / sim_s read 60.13 fps of a 60.00 display).
  j["output_fps"] = frames.empty() ? 0.0 : good / (double(frames.size()) * frame_period.to_seconds());
  j["torn_frames"] = torn;
  nlohmann::json util = nlohmann::json::array(), bursts = nlohmann::json::array();
  std::uint64_t conflict_total = 0;
  for (int bank = 0; bank < 2; ++bank) {
    const auto s = store.bank_stats(bank);
    util.push_back(elapsed_cycles ? double(s.busy_cycles) / double(elapsed_cycles) : 0.0);
    bursts.push_back(s.read_bursts + s.write_bursts);
    conflict_total += s.conflicts;
  }
  j["bank_utilisation"] = util;
  j["bank_bursts"] = bursts;
  j["bank_conflicts"] = conflict_total;
  j["sim_wall_s"] = wall_s;
  j["sim_mpix_per_s"] = double(frames.size()) * width * height / wall_s / 1e6;
  j["sim_frames_per_wall_s"] = double(frames.size()) / wall_s;
  j["sim_thread_cpu_s"] = g_sim_thread_cpu_s;
  j["sim_mpix_per_thread_cpu_s"] = g_sim_thread_cpu_s > 0 ? double(frames.size()) * width * height / g_sim_thread_cpu_s / 1e6 : 0.0;
  j["output_checksums"] = sums;
  j["output_sources"] = sources;
  return good;
}

void write_stats(const RunOptions& o, nlohmann::json& j) {
  if (run_interrupted()) j["interrupted"] = true;
  if (o.stats.empty()) return;
  j["version"] = version_json();  // what produced the file
  try {
    fileio::write_file(o.stats, j.dump(2) + "\n");
  } catch (const std::runtime_error& e) {
    throw UsageError(std::string("--stats: ") + e.what());
  }
}

}  // namespace lensvp::cli
