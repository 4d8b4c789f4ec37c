// lensvp: the virtual platform's command-line tool.  libsystemc supplies main() and calls
// sc_main(), so this is the entry point of every sub-command.
#include <iostream>
#include <systemc>
#include <map>
#include <string>

#include "cli/commands.h"

int sc_main(int argc, char** argv) {
  CLI::App app{"lensvp - virtual platform of FPGA lens-distortion correction hardware"};
  app.require_subcommand(1);
  std::map<std::string, lensvp::cli::Runner> runners;
  runners["lut"] = lensvp::cli::add_lut_command(app);
  runners["correct"] = lensvp::cli::add_correct_command(app);
  runners["run"] = lensvp::cli::add_run_command(app);
  runners["mesh"] = lensvp::cli::add_mesh_command(app);
  runners["energy"] = lensvp::cli::add_energy_command(app);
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
