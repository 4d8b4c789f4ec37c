#include "rv32_cpu/coverage.h"

#include <elf.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace lensvp::rv32 {

std::string find_addr2line() {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/bin");
  for (std::string d; std::getline(dirs, d, ':');) {
    const std::string p = (d.empty() ? "." : d) + "/riscv64-unknown-elf-addr2line";
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return "";
}

std::map<std::uint32_t, std::pair<std::string, unsigned>> source_lines(const std::string& addr2line,
                                                                       const std::string& elf,
                                                                       const std::vector<std::uint32_t>& addresses) {
  // The addresses go to addr2line's stdin from a temporary file, its answers come back on a
  // pipe: no shell, the paths are arguments.
  char in_name[] = "/tmp/lensvp-addr2line-XXXXXX";
  const int in = ::mkstemp(in_name);
  if (in < 0) throw std::runtime_error("--coverage: cannot make a temporary file for addr2line");
  std::string list;
  char buf[16];
  for (std::uint32_t a : addresses) {
    std::snprintf(buf, sizeof buf, "0x%x\n", a);
    list += buf;
  }
  const bool written = ::write(in, list.data(), list.size()) == ssize_t(list.size()) && ::lseek(in, 0, SEEK_SET) == 0;
  ::unlink(in_name);
  int out[2];
  if (!written || ::pipe(out) != 0) {
    ::close(in);
    throw std::runtime_error("--coverage: cannot feed addr2line");
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, in, 0);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  posix_spawn_file_actions_addclose(&fa, out[0]);
  const std::string e = "-e";
  std::vector<char*> argv = {const_cast<char*>(addr2line.c_str()), const_cast<char*>(e.c_str()),
                             const_cast<char*>(elf.c_str()), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, addr2line.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(in);
  ::close(out[1]);
  if (rc != 0) {
    ::close(out[0]);
    throw std::runtime_error("--coverage: cannot run " + addr2line);
  }
  std::string text;
  char chunk[65536];
  for (ssize_t n; (n = ::read(out[0], chunk, sizeof chunk)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    text.append(chunk, std::size_t(n));
  }
  ::close(out[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("--coverage: " + addr2line + " failed on " + elf);
  // One answer a line, in order: "/path/file.c:123", "file.c:45 (discriminator 2)", "??:0", "??:?".
  std::map<std::uint32_t, std::pair<std::string, unsigned>> lines;
  std::istringstream answers(text);
  std::string a;
  for (std::size_t i = 0; i < addresses.size() && std::getline(answers, a); ++i) {
    if (const auto sp = a.find(" ("); sp != std::string::npos) a.resize(sp);
    const auto colon = a.rfind(':');
    if (colon == std::string::npos || a.compare(0, 2, "??") == 0) continue;
    const unsigned line = unsigned(std::strtoul(a.c_str() + colon + 1, nullptr, 10));
    if (line == 0) continue;
    lines[addresses[i]] = {a.substr(0, colon), line};
  }
  return lines;
}

std::string Coverage::lcov(const ElfImage& image, const std::string& addr2line, const std::string& test_name) const {
  std::vector<std::uint32_t> addresses;  // every halfword of the code (instruction starts are among them)
  for (const auto& seg : image.segments)
    if (seg.flags & PF_X)
      for (std::uint32_t a = seg.addr & ~1u; a < seg.addr + seg.bytes.size(); a += 2) addresses.push_back(a);
  std::vector<std::pair<std::uint32_t, std::string>> functions;
  for (const auto& [name, s] : image.symbols)  // (functions: sized symbols in the code)
    for (const auto& seg : image.segments)
      if (s.size && (seg.flags & PF_X) && s.addr >= seg.addr && s.addr - seg.addr < seg.bytes.size())
        functions.emplace_back(s.addr, name);
  std::vector<std::uint32_t> query = addresses;
  for (const auto& f : functions) query.push_back(f.first);
  const auto where = source_lines(addr2line, image.path, query);

  struct File {
    std::map<unsigned, std::uint64_t> lines;  // line -> the most any of its instructions ran
    std::map<std::string, std::pair<unsigned, std::uint64_t>> functions;  // name -> first line, calls
  };
  std::map<std::string, File> files;
  for (std::uint32_t a : addresses) {
    const auto it = where.find(a);
    if (it == where.end()) continue;
    std::uint64_t& n = files[it->second.first].lines[it->second.second];
    n = std::max(n, at(a));
  }
  for (const auto& [addr, name] : functions) {
    const auto it = where.find(addr);
    if (it != where.end() && files.count(it->second.first))
      files[it->second.first].functions[name] = {it->second.second, at(addr)};
  }
  summary_ = Summary{};
  std::ostringstream o;
  for (const auto& [path, f] : files) {
    o << "TN:" << test_name << "\nSF:" << path << "\n";
    std::size_t fn_hit = 0, hit = 0;
    for (const auto& [name, fn] : f.functions) o << "FN:" << fn.first << "," << name << "\n";
    for (const auto& [name, fn] : f.functions) {
      o << "FNDA:" << fn.second << "," << name << "\n";
      fn_hit += fn.second > 0;
    }
    o << "FNF:" << f.functions.size() << "\nFNH:" << fn_hit << "\n";
    for (const auto& [line, n] : f.lines) {
      o << "DA:" << line << "," << n << "\n";
      hit += n > 0;
    }
    o << "LF:" << f.lines.size() << "\nLH:" << hit << "\nend_of_record\n";
    ++summary_.files;
    summary_.lines += f.lines.size(), summary_.lines_hit += hit;
    summary_.functions += f.functions.size(), summary_.functions_hit += fn_hit;
  }
  return o.str();
}

}  // namespace lensvp::rv32
