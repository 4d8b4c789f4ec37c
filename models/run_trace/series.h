// Run traces, plain C++: a bounded CSV table (the per-line and per-frame time series of
// `lensvp run --series / --frame-series`) and the window of frames or time that bounds every
// trace of a run.  The table is streamed: a row is written as it is made, nothing is held.
#pragma once

#include <cstdint>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "fileio/safe_file.h"

namespace lensvp::trace {

// Output frames first..last (inclusive) of a run, and/or simulated times [t0, t1) (µs).
struct TraceWindow {
  int first_frame = 0, last_frame = std::numeric_limits<int>::max();
  double t0_us = 0, t1_us = std::numeric_limits<double>::infinity();
  bool has_frame(int f) const { return f >= first_frame && f <= last_frame; }
  bool has_time(double t_us) const { return t_us >= t0_us && t_us < t1_us; }
  // Does [a, b] (µs) touch the window?
  bool overlaps(double a_us, double b_us) const { return b_us >= t0_us && a_us < t1_us; }
};

// One CSV file: a header, then rows of cells; numbers written with enough digits to read back.
// Written as fileio::OutputFile (a temporary beside the file, renamed by commit(); a device
// or FIFO in place): a run that fails or is cut off leaves the old file, or none.
class CsvTable {
 public:
  CsvTable(const std::string& path, const std::vector<std::string>& columns);
  // Cells of one row, in column order (the count is checked).
  CsvTable& cell(double v);
  CsvTable& cell(std::int64_t v);
  CsvTable& cell(const std::string& v);
  CsvTable& empty();  // no value (e.g. PSNR of a frame with nothing decoded yet)
  void end_row();
  std::uint64_t rows() const { return rows_; }
  const std::string& path() const { return path_; }
  // Flush and close, checked (throws std::runtime_error "cannot write 'PATH': reason"); then
  // commit() puts the file in place.
  void finish() { file_.finish(); }
  void commit() { file_.commit(); }

 private:
  void sep();
  std::string path_;
  fileio::OutputFile file_;
  std::ostream& out_;
  std::size_t columns_, in_row_ = 0;
  std::uint64_t rows_ = 0;
};

}  // namespace lensvp::trace
