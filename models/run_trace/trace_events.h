// The Chrome / Perfetto trace-event format (`lensvp run --timeline FILE.json`), plain C++:
// {"traceEvents": [...], "displayTimeUnit": "ns"} with complete events (ph "X": ts and dur),
// instant events (ph "i") and thread_name metadata (ph "M"); ts in µs of simulated time.
// One track (tid) per initiator and per target port.  Streamed: events are written as they
// come (Perfetto and chrome://tracing sort them), only those inside the trace window, and
// the count of each kind is kept for the run's stats.
#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "fileio/safe_file.h"
#include "run_trace/series.h"

namespace lensvp::trace {

class TraceEvents {
 public:
  // Written as fileio::OutputFile: the file appears, whole, at commit(); a run that fails or is
  // cut off before leaves the old file, or none.
  // At most max_bytes of events: past that the rest are left out (truncated(), one warning).
  TraceEvents(const std::string& path, TraceWindow window, std::string process_name,
              std::uint64_t max_bytes = std::uint64_t(1) << 30);
  bool truncated() const { return truncated_; }

  // A track: its id and the name Perfetto shows (thread_name metadata).
  int track(const std::string& name);
  // A span [ts, ts + dur] (µs) on a track; `category` groups events (and counts them).  args:
  // a JSON object's text, or empty.  (Events are formatted directly: a run writes hundreds of
  // thousands; names and categories are the glue's own, with nothing to escape.)
  void complete(int tid, const std::string& name, const char* category, double ts_us, double dur_us,
                const std::string& args = std::string());
  // A point in time; global: drawn across every track (vsync).
  void instant(int tid, const std::string& name, const char* category, double ts_us, bool global = false);

  // Events written, by category.
  const std::map<std::string, std::uint64_t>& counts() const { return counts_; }
  const TraceWindow& window() const { return window_; }
  // Closes the array and the object, flushes and closes the file, checked (throws
  // std::runtime_error "cannot write 'PATH': reason"); commit() then puts it in place.
  void close();
  void commit() { file_.commit(); }

 private:
  void write(const nlohmann::json& e, const char* category);
  void write_raw(const char* text, std::size_t n, const char* category);
  fileio::OutputFile file_;
  std::ostream& out_;
  TraceWindow window_;
  bool first_ = true, closed_ = false, truncated_ = false;
  std::uint64_t bytes_, max_bytes_;
  std::string path_;
  int next_tid_ = 1;
  std::map<std::string, std::uint64_t> counts_;
};

}  // namespace lensvp::trace
