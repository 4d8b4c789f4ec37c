#include "run_trace/signal_trace.h"

#include <cmath>
#include <fstream>
#include <stdexcept>

#define SC_INCLUDE_DYNAMIC_PROCESSES
#include <systemc>

namespace lensvp::trace {

namespace {
constexpr std::uint64_t kBytesPerChange = 20;  // a change and its time stamp, about, in SystemC's VCD
fileio::ForeignOutput vcd_output(const std::string& path) {
  try {
    return fileio::ForeignOutput(vcd_path(path), ".vcd");
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
}
}  // namespace

std::string vcd_path(const std::string& path) {
  return path.size() > 4 && path.compare(path.size() - 4, 4, ".vcd") == 0 ? path : path + ".vcd";
}

SignalTrace::SignalTrace(sc_core::sc_module_name name, const std::string& path, TraceWindow window,
                         std::uint64_t max_bytes)
    : sc_module(name), output_(vcd_output(path)), window_(window), max_changes_(max_bytes / kBytesPerChange) {
  // SystemC adds ".vcd" to the name it is given.
  const std::string& where = output_.write_path();
  // (a device written in place: SystemC would add ".vcd" to its name; such a path is refused)
  if (vcd_path(where) != where) throw std::invalid_argument("cannot write a VCD to '" + where + "': a device or FIFO must end in .vcd");
  const std::string base = where.substr(0, where.size() - 4);
  // SystemC's VCD writer fails late (and hard) on a file it cannot open: check first.
  if (!std::ofstream(where, std::ios::app)) throw std::invalid_argument("cannot write '" + vcd_path(path) + "'");
  // (SystemC's note about the default timescale, 1 ps, says nothing the README does not)
  sc_core::sc_report_handler::set_actions("default timescale unit used for tracing", sc_core::SC_INFO,
                                          sc_core::SC_DO_NOTHING);
  file_ = sc_core::sc_create_vcd_trace_file(base.c_str());
  if (!file_) throw std::invalid_argument("cannot write '" + path + "'");
  SC_HAS_PROCESS(SignalTrace);
  SC_METHOD(apply);
  sensitive << wake_;
  dont_initialize();
  if (std::isfinite(window_.t1_us)) SC_THREAD(close_at_window_end);
}

void SignalTrace::close_at_window_end() {
  wait(sc_core::sc_time(window_.t1_us, sc_core::SC_US));
  end_step();
  // SystemC writes the time stamp of the close: the window's end.
  sc_core::sc_close_vcd_trace_file(file_);
  file_ = nullptr;
}

SignalTrace::~SignalTrace() {
  if (file_) sc_core::sc_close_vcd_trace_file(file_);
}

void SignalTrace::commit() {
  if (file_) {
    end_step();
    sc_core::sc_close_vcd_trace_file(file_);
    file_ = nullptr;
  }
  output_.commit();
}

std::int64_t SignalTrace::value(int id) const {
  const int s = slot_[std::size_t(id)];
  return s >= 0 ? std::int64_t(*values_[std::size_t(s)]) : std::int64_t(*wires_[std::size_t(-1 - s)]);
}

std::uint64_t SignalTrace::step_changes() const {
  if (step_ == sc_core::SC_ZERO_TIME) return 0;  // time 0: the initial values ($dumpvars)
  std::uint64_t n = 0;
  for (int id : touched_) n += value(id) != written_[std::size_t(id)];
  return n;
}

void SignalTrace::end_step() {
  changes_ += step_changes();
  for (int id : touched_) written_[std::size_t(id)] = value(id), is_touched_[std::size_t(id)] = false;
  touched_.clear();
}

std::uint64_t SignalTrace::changes() const { return changes_ + step_changes(); }

int SignalTrace::add(const std::string& name, int bits, std::int64_t initial) {
  const int id = int(slot_.size());
  if (bits == 1) {
    wires_.push_back(std::make_unique<bool>(initial != 0));
    sc_core::sc_trace(file_, *wires_.back(), name);
    slot_.push_back(-1 - int(wires_.size() - 1));
  } else {
    values_.push_back(std::make_unique<sc_dt::int64>(initial));
    sc_core::sc_trace(file_, *values_.back(), name, bits);
    slot_.push_back(int(values_.size() - 1));
  }
  written_.push_back(bits == 1 ? std::int64_t(initial != 0) : initial);
  is_touched_.push_back(false);
  return id;
}

void SignalTrace::post_rises(const sc_core::sc_signal_in_if<bool>& s, int id) {
  sc_core::sc_spawn_options opts;
  opts.spawn_method();
  opts.dont_initialize();
  opts.set_sensitivity(&s.value_changed_event());
  const sc_core::sc_signal_in_if<bool>* sig = &s;
  sc_core::sc_spawn(
      [this, sig, id] {
        if (sig->read()) post(id, sc_core::sc_time_stamp(), 1);
      },
      sc_core::sc_gen_unique_name("rises"), &opts);
}

void SignalTrace::post(int id, sc_core::sc_time at, std::int64_t v) {
  const double us = at.to_seconds() * 1e6;
  if (!window_.has_time(us) || truncated_) return;
  if (seq_ >= max_changes_) {
    truncated_ = true;
    const std::string m = "--vcd: the trace window's value changes passed " +
                          std::to_string(max_changes_ * kBytesPerChange / 1000000) +
                          " MB; the rest are left out (narrow --trace-window or raise --trace-max-mb)";
    SC_REPORT_WARNING("lensvp/trace", m.c_str());
    return;
  }
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  if (at < now) at = now;
  queue_.push({at, seq_++, id, v});
  wake_.notify(at - now);  // an earlier notification replaces a later one
}

void SignalTrace::apply() {
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  if (!file_) return;  // closed at the window's end
  if (now != step_) end_step(), step_ = now;  // SystemC wrote the last step's values when time moved on
  while (!queue_.empty() && queue_.top().at <= now) {
    const Change c = queue_.top();
    queue_.pop();
    const int s = slot_[std::size_t(c.id)];
    if (s >= 0) *values_[std::size_t(s)] = c.v;
    else *wires_[std::size_t(-1 - s)] = c.v != 0;
    if (!is_touched_[std::size_t(c.id)]) is_touched_[std::size_t(c.id)] = true, touched_.push_back(c.id);
  }
  if (!queue_.empty()) wake_.notify(queue_.top().at - now);
}

}  // namespace lensvp::trace
