// lensvp: the virtual platform's command-line tool.  libsystemc supplies main() and calls
// sc_main(), so this is the entry point of every sub-command.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <systemc>
#include <map>
#include <string>

#include "cli/checked_options.h"
#include "cli/commands.h"
#include "cli/run_common.h"
#include "cli/version.h"

// libsystemc prints its banner before sc_main runs unless this variable says DISABLE; a
// command-line tool's stderr is for its own messages.  Set before main() (a user's own
// setting wins).
static const bool kQuietBanner = setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "DISABLE", 0) == 0;

// The model's reports (warnings such as underruns, errors) are diagnostics: to stderr, so
// that stdout carries only a command's results (its summary, --json).  One line each:
// severity, id, message and where in the simulation — not SystemC's "In file:" with the
// build's source path, which says nothing to a user (`run --verbose` appends it).  The other actions (log file, stop,
// abort, throw) stay SystemC's.
void report_to_stderr(const sc_core::sc_report& rep, const sc_core::sc_actions& actions) {
  if (actions & sc_core::SC_DISPLAY) {
    static const char* const kSeverity[] = {"Info", "Warning", "Error", "Fatal"};
    const int sev = rep.get_severity();
    std::string line = std::string(kSeverity[sev >= 0 && sev < 4 ? sev : 3]) + ": " + rep.get_msg_type() + ": " +
                       rep.get_msg();
    const char* process = rep.get_process_name();
    if (process && *process) {
      char at[48];
      std::snprintf(at, sizeof at, " at %.6f ms]", rep.get_time().to_seconds() * 1e3);
      line += std::string(" [") + process + at;
    }
    if (lensvp::cli::report_sources_shown() && rep.get_file_name() && *rep.get_file_name())
      line += std::string(" (") + rep.get_file_name() + ":" + std::to_string(rep.get_line_number()) + ")";
    for (char& c : line)
      if (c == '\n') c = ' ';
    std::cerr << line << std::endl;
  }
  sc_core::sc_report_handler::default_handler(rep, actions & ~sc_core::sc_actions(sc_core::SC_DISPLAY));
}

// An error is one line: a value the user gave with a newline in it is shown escaped (\n).
std::string one_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  for (std::size_t i = 0; (i = s.find('\n', i)) != std::string::npos; i += 2) s.replace(i, 1, "\\n");
  return s;
}

int sc_main(int argc, char** argv) {
  (void)kQuietBanner;
  // A file-size limit (ulimit -f) makes a write fail with EFBIG, reported as any failed
  // write, instead of killing the process.
  std::signal(SIGXFSZ, SIG_IGN);
  if (argc > 1 && lensvp::cli::is_study_command(argv[1])) return lensvp::cli::exec_study_command(argc, argv);
  sc_core::sc_report_handler::set_handler(report_to_stderr);
  CLI::App app{"lensvp - virtual platform of FPGA lens-distortion correction hardware"};
  app.require_subcommand(1);
  app.set_version_flag("--version", lensvp::cli::version_text(), "print the version, the git revision and the libraries', then exit");
  std::map<std::string, lensvp::cli::Runner> runners;
  runners["lut"] = lensvp::cli::add_lut_command(app);
  runners["correct"] = lensvp::cli::add_correct_command(app);
  runners["run"] = lensvp::cli::add_run_command(app, argc, argv);
  runners["params"] = lensvp::cli::add_params_command(app, argc, argv);
  runners["calibrate"] = lensvp::cli::add_calibrate_command(app);
  runners["mesh"] = lensvp::cli::add_mesh_command(app);
  runners["energy"] = lensvp::cli::add_energy_command(app);
  runners["memory"] = lensvp::cli::add_memory_command(app);
  lensvp::cli::add_study_commands(app);
  lensvp::cli::harden_options(app);
  const auto is_command = [&app](const char* name) {
    try {
      return app.get_subcommand(name) != nullptr;
    } catch (const CLI::OptionNotFound&) {
      return false;
    }
  };
  if (argc > 1 && argv[1][0] != '-' && !is_command(argv[1])) {
    std::string names;
    for (const auto* sub : app.get_subcommands([](const CLI::App*) { return true; }))
      names += (names.empty() ? "" : ", ") + sub->get_name();
    std::cerr << "lensvp: '" << argv[1] << "' is not a command; the commands are " << names << " (see lensvp --help)\n";
    return 2;
  }
  // An empty value is not "unset" (CLI11 would call it missing, or take it as 0).
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.size() > 2 && a.rfind("--", 0) == 0 && a.back() == '=') {
      std::cerr << "lensvp: " << a.substr(0, a.size() - 1) << ": empty value; give a value (see lensvp --help)\n";
      return 2;
    }
    if (a.empty()) {
      const std::string prev = i > 1 ? argv[i - 1] : "";
      std::cerr << "lensvp: " << (prev.rfind("-", 0) == 0 ? prev + ": empty value" : std::string("an empty argument"))
                << "; give a value (see lensvp --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "lensvp: " << one_line(e.what()) << " (see lensvp --help)\n";
    return 2;
  }
  for (auto* sub : app.get_subcommands()) {
    try {
      return runners.at(sub->get_name())();
    } catch (const sc_core::sc_report& e) {  // a model's error: its message, without SystemC's "In file:" lines
      std::cerr << "lensvp " << sub->get_name() << ": " << one_line(e.get_msg()) << "\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "lensvp " << sub->get_name() << ": " << one_line(e.what()) << "\n";
      return 2;
    }
  }
  return 2;
}
