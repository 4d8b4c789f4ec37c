#include "cli/outputs.h"

#include <sys/stat.h>
#include <unistd.h>

#include "cli/commands.h"

namespace lensvp::cli {

namespace fs = std::filesystem;

fs::path canonical_path(const std::string& path) {
  std::error_code ec;
  fs::path abs = fs::absolute(path, ec);
  // A dangling symlink names its target (a file not there yet): follow the links by hand,
  // since weakly_canonical stops at the first that does not resolve.
  for (int hops = 0; hops < 40 && fs::is_symlink(fs::symlink_status(abs, ec)); ++hops) {
    const fs::path target = fs::read_symlink(abs, ec);
    if (ec) break;
    abs = target.is_absolute() ? target : abs.parent_path() / target;
  }
  fs::path p = fs::weakly_canonical(abs, ec);
  if (ec) p = fs::absolute(path);
  return p.lexically_normal();
}

namespace {

// The directory a new file or directory would go into: the nearest existing ancestor must
// be a directory this process can write.
void check_parent(const std::string& option, const std::string& path) {
  fs::path dir = fs::absolute(path).lexically_normal().parent_path();
  fs::path missing;
  std::error_code ec;
  while (!dir.empty() && !fs::exists(dir, ec)) missing = dir, dir = dir.parent_path();
  if (!missing.empty() && option != "--out")
    throw UsageError(option + " '" + path + "': directory '" + missing.string() + "' does not exist");
  if (!fs::is_directory(dir, ec)) throw UsageError(option + " '" + path + "': '" + dir.string() + "' is not a directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw UsageError(option + " '" + path + "': directory '" + dir.string() + "' is not writable");
}

}  // namespace

void OutputPaths::distinct(const std::string& option, const std::string& path, bool is_input) {
  const fs::path c = canonical_path(path);
  for (const auto& [other, p] : outputs_)
    if (p == c)
      throw UsageError(option + " and " + other + " name the same file '" + path + "': give each its own");
  if (!is_input)
    for (const auto& [other, p] : inputs_)
      if (p == c) throw UsageError(option + " '" + path + "' is the " + other + " input: it would be overwritten");
  (is_input ? inputs_ : outputs_).emplace_back(option, c);
}

void OutputPaths::input(const std::string& option, const std::string& path) {
  if (path.empty() || path[0] == '@' || path == "-") return;
  const fs::path c = canonical_path(path);
  for (const auto& [other, p] : outputs_)
    if (p == c) throw UsageError(other + " '" + path + "' is the " + option + " input: it would be overwritten");
  inputs_.emplace_back(option, c);
}

void OutputPaths::file(const std::string& option, const std::string& path) {
  if (path.empty()) throw UsageError(option + ": empty file name");
  if (path == "-")
    throw UsageError(option + " '-': give a file name (standard output is /dev/stdout; '-' would be a file named '-')");
  const std::string base = fs::path(path).filename().string();
  if (path.back() == '/' || base == ".vcd")
    throw UsageError(option + " '" + path + "' names a directory, not a file in it; give a file name");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw UsageError(option + " '" + path + "' is a directory; give a file name");
    if (S_ISREG(st.st_mode) && !force_) throw UsageError("'" + path + "' exists; pass --force to overwrite it");
    if (!S_ISREG(st.st_mode)) {  // a device or a FIFO: written in place
      distinct(option, path, false);
      return;
    }
  }
  check_parent(option, path);
  distinct(option, path, false);
}

void OutputPaths::directory(const std::string& option, const std::string& path, const std::string& first) {
  if (path.empty()) throw UsageError(option + ": empty directory name");
  std::error_code ec;
  if (fs::exists(path, ec)) {
    if (!fs::is_directory(path, ec)) throw UsageError(option + " '" + path + "' is not a directory");
    if (::access(path.c_str(), W_OK | X_OK) != 0) throw UsageError(option + " '" + path + "': directory is not writable");
    if (!force_ && fs::exists(fs::path(path) / first, ec))
      throw UsageError("'" + path + "' already holds frames; pass --force to overwrite them");
  } else {
    check_parent(option, path);
  }
  distinct(option, path, false);
}

}  // namespace lensvp::cli
