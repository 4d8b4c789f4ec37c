// The output paths of one command, checked before any work is done: an empty name, a
// directory given for a file, a directory that does not exist or cannot be written, an
// existing file without --force, and two outputs (or an output and an input) naming the
// same file however they are spelt (./a.cfg, ../dir/a.cfg, a symlink) are refused with one
// line.  The files are then written with fileio::write_file (whole or not at all).
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace lensvp::cli {

// The path as the file system resolves it (symlinks of its existing part, ., ..).
std::filesystem::path canonical_path(const std::string& path);

class OutputPaths {
 public:
  explicit OutputPaths(bool force) : force_(force) {}
  // A file the command reads (an output must not name it).
  void input(const std::string& option, const std::string& path);
  // A file the command writes, given by `option` ("--stats").  An existing non-regular file
  // (/dev/stdout, a FIFO) is written in place and needs no --force.
  void file(const std::string& option, const std::string& path);
  // A directory the command fills (created when the work starts); `first` is the file whose
  // presence means it already holds outputs ("frame_00000.png").
  void directory(const std::string& option, const std::string& path, const std::string& first);

 private:
  void distinct(const std::string& option, const std::string& path, bool is_input);
  bool force_;
  std::vector<std::pair<std::string, std::filesystem::path>> outputs_, inputs_;
};

}  // namespace lensvp::cli
