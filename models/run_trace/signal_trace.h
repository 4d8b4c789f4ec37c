// Waveforms of a board's key signals (`lensvp run --vcd FILE`): a SystemC VCD trace file
// (sc_create_vcd_trace_file, sc_trace) over values that the run's probes set at the model's
// own events — a line, a burst, a frame, an interrupt — never per pixel.  The models run ahead
// of the kernel's time (temporal decoupling), so a change is posted with the simulated time it
// happens at and applied when the kernel reaches that time (one SC_METHOD on a timed queue);
// the VCD then shows it at its own time.  Only changes inside the trace window are posted.
// Real signals of the board (the interrupt line) are traced as they are.
#pragma once

#include <cstdint>
#include <memory>
#include <queue>
#include <string>
#include <systemc>
#include <vector>

#include "fileio/safe_file.h"
#include "run_trace/series.h"

namespace lensvp::trace {

// The file a VCD named `path` is written to: `path`, with ".vcd" added unless it ends so
// (sc_create_vcd_trace_file's rule).
std::string vcd_path(const std::string& path);

class SignalTrace : public sc_core::sc_module {
 public:
  // path: the VCD file (".vcd" is added when missing).  SystemC writes a temporary beside it
  // (fileio::ForeignOutput; a device or FIFO in place); commit() closes the trace file and
  // puts it in place, checked (throws std::runtime_error "cannot write 'PATH': reason").  Not
  // committed, the file is left as it was.
  // At most about max_bytes of value changes (each ~20 bytes in the file): past that the rest are
  // left out (truncated(), one warning).
  SignalTrace(sc_core::sc_module_name name, const std::string& path, TraceWindow window,
              std::uint64_t max_bytes = std::uint64_t(1) << 30);
  bool truncated() const { return truncated_; }
  ~SignalTrace() override;
  void commit();

  // A traced value (its name in the VCD, its width in bits; 1: a wire).
  int add(const std::string& name, int bits, std::int64_t initial = 0);
  // Traces one of the board's own signals as it is.
  template <class T>
  void add_signal(const sc_core::sc_signal_in_if<T>& s, const std::string& name) {
    sc_core::sc_trace(file_, s, name);
  }
  // Posts 1 to trace `id` whenever signal `s` rises, at the kernel's time (a signal that a
  // decoupled process lowers again in the same time step would not show otherwise: its fall is
  // posted by whoever lowers it, at that process's own time).
  void post_rises(const sc_core::sc_signal_in_if<bool>& s, int id);
  // Value `v` of trace `id` from simulated time `at` on (at least the kernel's now).
  void post(int id, sc_core::sc_time at, std::int64_t v);
  // Value changes in the file: as SystemC writes them, one a traced value a time step where it
  // ends different from the step before (those at time 0 are the file's initial values).
  std::uint64_t changes() const;

 private:
  struct Change {
    sc_core::sc_time at;
    std::uint64_t seq;
    int id;
    std::int64_t v;
    bool operator>(const Change& o) const { return at != o.at ? at > o.at : seq > o.seq; }
  };
  void apply();
  // The window's end: the file ends there (SystemC's last time stamp), every value as it was.
  void close_at_window_end();
  std::int64_t value(int id) const;
  std::uint64_t step_changes() const;  // of the time step in progress
  void end_step();

  fileio::ForeignOutput output_;
  sc_core::sc_trace_file* file_;
  TraceWindow window_;
  std::vector<int> slot_;  // id -> index in values_ (>= 0) or wires_ (-1 - index)
  std::vector<std::unique_ptr<bool>> wires_;
  std::vector<std::unique_ptr<sc_dt::int64>> values_;
  std::priority_queue<Change, std::vector<Change>, std::greater<Change>> queue_;
  std::uint64_t seq_ = 0, changes_ = 0, max_changes_;
  std::vector<std::int64_t> written_;  // id -> the value the file holds
  std::vector<int> touched_;           // ids set in the time step `step_`
  std::vector<bool> is_touched_;
  sc_core::sc_time step_;
  bool truncated_ = false;
  sc_core::sc_event wake_;
};

}  // namespace lensvp::trace
