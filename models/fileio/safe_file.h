// Files the tool writes and the text files it reads, safely: an output is written whole or
// not at all (a temporary file beside it, renamed over it once every write and the close
// succeeded), and a text reader never takes more than a bounded file size or line length.
#pragma once

#include <cstddef>
#include <fstream>
#include <stdexcept>
#include <string>

namespace lensvp::fileio {

// Writes `data` to `path`.  A regular file (or a new one) is written to a temporary file in
// the same directory and renamed over `path` on success, so a failure (full disk, a signal)
// never leaves a partial file; an existing non-regular file (a device such as /dev/stdout or
// /dev/full, a FIFO) is written in place.  Every write, the flush and the close are checked:
// throws std::runtime_error "cannot write 'PATH': <reason>" on any failure (nothing left behind).
void write_file(const std::string& path, const std::string& data);
void write_file(const std::string& path, const void* data, std::size_t size);

// The same for a file written piece by piece (a trace): stream() is the file; commit()
// flushes, closes, checks and renames it into place (throws as write_file); destroyed without
// commit() (an error on the way), the temporary file is removed and `path` is untouched.
class OutputFile {
 public:
  explicit OutputFile(std::string path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  std::ostream& stream() { return out_; }
  // Flushes and closes the temporary file, checking both (throws as write_file); then
  // commit() only renames.  Several outputs of one command: finish() them all, then commit()
  // them all, so that one that cannot be written leaves none written.
  void finish();
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_, temp_;  // temp_ empty: written in place
  std::ofstream out_;
  bool done_ = false, finished_ = false;
  int slot_ = -1;  // its place in the list a signal handler removes
};

// A file another library writes by its name (SystemC's VCD writer): write_path() is where it
// should write — a temporary beside `path`, ending in `suffix` (the writer may insist on an
// extension), or `path` itself when that is a device or a FIFO.  Once the writer has closed it,
// commit() checks that the file can still grow by one byte at its end (a full disk or a
// file-size limit refuse it: the writer's own errors are not visible here), and renames it into
// place (throws as write_file).  Destroyed without commit(), the temporary is removed.
class ForeignOutput {
 public:
  ForeignOutput(std::string path, const std::string& suffix);
  ~ForeignOutput();
  ForeignOutput(const ForeignOutput&) = delete;
  ForeignOutput& operator=(const ForeignOutput&) = delete;
  const std::string& write_path() const { return write_path_; }
  void commit();

 private:
  std::string path_, write_path_, temp_;
  bool done_ = false;
  int slot_ = -1;
};

// A file's contents for a text reader: refused (std::invalid_argument, one line naming
// `what`, the file and the limit) when it is missing, not a regular file or a character
// device (a FIFO would block), or larger than max_bytes (counted as read: /dev/zero is
// refused too).  LineReader refuses the same.
std::string read_bounded(const std::string& path, const std::string& what, std::size_t max_bytes);

// Lines of a text file (read as it goes, within max_bytes), each at most max_line characters ('\r\n' taken as
// '\n'); a longer line is refused as "PATH:N: line longer than max_line characters".
class LineReader {
 public:
  LineReader(const std::string& path, const std::string& what, std::size_t max_bytes, std::size_t max_line = 4096);
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;
  // The next line (without its newline); false at the end of the file.
  bool next(std::string& line);
  int line_no() const { return line_no_; }

 private:
  std::invalid_argument too_big() const;
  std::string path_, what_, buf_;
  std::size_t max_bytes_, max_line_, pos_ = 0, read_ = 0;
  int fd_ = -1, line_no_ = 0;
  bool eof_ = false;
};

// Async-signal-safe: removes the temporary files of the outputs in progress (write_file,
// OutputFile, ForeignOutput; up to eight at once), for a signal handler about to _exit.
void remove_pending_temporary() noexcept;

}  // namespace lensvp::fileio
