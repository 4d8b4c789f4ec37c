// lensvp: the virtual platform's command-line tool.  libsystemc supplies main() and calls
// sc_main(), so this is the entry point of every sub-command.
#include <cstdlib>
#include <iostream>
#include <systemc>
#include <map>
#include <string>

#include "cli/commands.h"
#include "cli/version.h"

// libsystemc prints its banner before sc_main runs unless this variable says DISABLE; a
// command-line tool's stderr is for its own messages.  Set before main() (a user's own
// setting wins).
static const bool kQuietBanner = setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "DISABLE", 0) == 0;

// The model's reports (warnings such as underruns, errors) are diagnostics: to stderr, so
// that stdout carries only a command's results (its summary, --json).  The other actions
// (log file, stop, abort, throw) stay SystemC's.
void report_to_stderr(const sc_core::sc_report& rep, const sc_core::sc_actions& actions) {
  if (actions & sc_core::SC_DISPLAY) std::cerr << "\n" << sc_core::sc_report_compose_message(rep) << std::endl;
  sc_core::sc_report_handler::default_handler(rep, actions & ~sc_core::sc_actions(sc_core::SC_DISPLAY));
}

int sc_main(int argc, char** argv) {
  (void)kQuietBanner;
  if (argc > 1 && lensvp::cli::is_study_command(argv[1])) return lensvp::cli::exec_study_command(argc, argv);
  sc_core::sc_report_handler::set_handler(report_to_stderr);
  CLI::App app{"lensvp - virtual platform of FPGA lens-distortion correction hardware"};
  app.require_subcommand(1);
  app.set_version_flag("--version", lensvp::cli::version_text(), "print the version, the git revision and the libraries', then exit");
  std::map<std::string, lensvp::cli::Runner> runners;
  runners["lut"] = lensvp::cli::add_lut_command(app);
  runners["correct"] = lensvp::cli::add_correct_command(app);
  runners["run"] = lensvp::cli::add_run_command(app);
  runners["calibrate"] = lensvp::cli::add_calibrate_command(app);
  runners["mesh"] = lensvp::cli::add_mesh_command(app);
  runners["energy"] = lensvp::cli::add_energy_command(app);
  lensvp::cli::add_study_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "lensvp: " << e.what() << " (see lensvp --help)\n";
    return 2;
  }
  for (auto* sub : app.get_subcommands()) {
    try {
      return runners.at(sub->get_name())();
    } catch (const std::exception& e) {
      std::cerr << "lensvp " << sub->get_name() << ": " << e.what() << "\n";
      return 2;
    }
  }
  return 2;
}
