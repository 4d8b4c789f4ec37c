// lensvp sweep / lensvp report: design-space studies.  The studies run on Snakemake and the
// report draws with matplotlib, so both are Python (scripts/study/); these commands hand the
// whole command line to them, with this binary as the one the sweep runs.
#include <cerrno>
#include <climits>
#include <cstring>
#include <iostream>
#include <string>
#include <unistd.h>
#include <vector>

#include "cli/commands.h"

#ifndef LENSVP_SOURCE_DIR
#error "LENSVP_SOURCE_DIR: the source tree holding scripts/study/"
#endif

namespace lensvp::cli {

namespace {

std::string self_path() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  return n > 0 ? std::string(buf, std::size_t(n)) : std::string();
}

}  // namespace

bool is_study_command(const char* name) {
  return name && (std::strcmp(name, "sweep") == 0 || std::strcmp(name, "report") == 0);
}

int exec_study_command(int argc, char** argv) {
  const std::string name = argv[1];
  // Debian's python3 (python3-yaml, snakemake, python3-matplotlib); a python3 earlier on PATH may lack them.
  const char* python = std::getenv("LENSVP_PYTHON") ? std::getenv("LENSVP_PYTHON") : "/usr/bin/python3";
  const std::string script = std::string(LENSVP_SOURCE_DIR) + "/scripts/study/" + name + ".py";
  std::vector<std::string> args{python, script, "--lensvp", self_path()};
  for (int i = 2; i < argc; ++i) args.emplace_back(argv[i]);
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  execv(python, cargs.data());
  std::cerr << "lensvp " << name << ": cannot run " << python << " " << script << ": " << std::strerror(errno) << "\n";
  return 2;
}

void add_study_commands(CLI::App& app) {
  // Listed in --help; the command line itself goes to exec_study_command before CLI11 sees it.
  app.add_subcommand("sweep", "design-space study on Snakemake: sweep STUDY.yaml [-j N] [--out DIR] (see sweep --help)");
  app.add_subcommand("report", "HTML report with plots of a sweep's results: report DIR (see report --help)");
}

}  // namespace lensvp::cli
