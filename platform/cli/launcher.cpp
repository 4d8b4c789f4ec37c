// lensvp: the command users run.  Loading libsystemc and OpenCV costs ~30 ms before main()
// (libsystemc alone clears a 3 MB heap at static initialisation), which is the whole cost of
// `lensvp --help`.  So this launcher links neither: it answers --help, CMD --help and --version
// itself, with the texts the build recorded from lensvp-main (help_texts.cmake: never out of
// step with it), and hands every other command line, unchanged, to lensvp-main beside it
// (execv: the same process, its signals and exit status).
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unistd.h>

#include "lensvp_help_texts.h"

namespace {

bool is_help(const char* a) { return std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0; }

// Prints a recorded text with the program name it was recorded under replaced by ours.
int print(const char* text, const char* argv0) {
  const std::string marker = "{{argv0}}";
  std::string out(text);
  for (std::size_t at = out.find(marker); at != std::string::npos; at = out.find(marker, at + std::strlen(argv0)))
    out.replace(at, marker.size(), argv0);
  return std::fwrite(out.data(), 1, out.size(), stdout) == out.size() && std::fflush(stdout) == 0 ? 0 : 1;
}

std::string beside_this_executable(const char* name) {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  std::string dir = n > 0 ? std::string(buf, std::size_t(n)) : std::string();
  dir = dir.substr(0, dir.find_last_of('/') + 1);
  return dir + name;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && is_help(argv[1])) return print(kTopHelp, argv[0]);
  if (argc == 2 && std::strcmp(argv[1], "--version") == 0) return print(kVersion, argv[0]);
  if (argc == 3 && is_help(argv[2]))
    for (const CommandHelp& c : kCommandHelp)
      if (std::strcmp(argv[1], c.command) == 0) return print(c.text, argv[0]);
  // Large blocks (frame-store banks, frames, libsystemc's 3 MB scratch heap) on transparent huge
  // pages, and the heap grown 8 MB at a time so that it has whole huge pages to give: about 2,000
  // fewer page faults a run, which are dear on a virtual machine (a 10-frame rc100 run: 88 -> 69 ms,
  // peak RSS no higher).  A user's own glibc tunables are kept and win.
  std::string tunables = std::getenv("GLIBC_TUNABLES") ? std::getenv("GLIBC_TUNABLES") : "";
  for (const char* tunable : {"glibc.malloc.hugetlb=1", "glibc.malloc.top_pad=8388608"}) {
    const std::string name(tunable, std::strchr(tunable, '=') + 1);
    if (tunables.find(name) != std::string::npos) continue;
    tunables += (tunables.empty() ? "" : ":") + std::string(tunable);
  }
  setenv("GLIBC_TUNABLES", tunables.c_str(), 1);
  const std::string main_path = beside_this_executable("lensvp-main");
  execv(main_path.c_str(), argv);
  std::fprintf(stderr, "lensvp: cannot run %s: %s\n", main_path.c_str(), std::strerror(errno));
  return 2;
}
