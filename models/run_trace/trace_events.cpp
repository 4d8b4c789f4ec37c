#include "run_trace/trace_events.h"

#include <stdexcept>

namespace lensvp::trace {

namespace {
constexpr int kPid = 1;  // one board a run
}

TraceEvents::TraceEvents(const std::string& path, TraceWindow window, std::string process_name)
    : out_(path), window_(window) {
  if (!out_) throw std::invalid_argument("cannot write '" + path + "'");
  out_ << "{\"displayTimeUnit\":\"ns\",\"traceEvents\":[\n";
  write({{"ph", "M"}, {"pid", kPid}, {"tid", 0}, {"name", "process_name"}, {"args", {{"name", process_name}}}},
        nullptr);
}

TraceEvents::~TraceEvents() { close(); }

void TraceEvents::close() {
  if (closed_) return;
  closed_ = true;
  out_ << "\n]}\n";
  out_.close();
}

void TraceEvents::write(const nlohmann::json& e, const char* category) {
  out_ << (first_ ? "" : ",\n") << e.dump();
  first_ = false;
  if (category) ++counts_[category];
}

int TraceEvents::track(const std::string& name) {
  const int tid = next_tid_++;
  write({{"ph", "M"}, {"pid", kPid}, {"tid", tid}, {"name", "thread_name"}, {"args", {{"name", name}}}}, nullptr);
  write({{"ph", "M"}, {"pid", kPid}, {"tid", tid}, {"name", "thread_sort_index"}, {"args", {{"sort_index", tid}}}},
        nullptr);
  return tid;
}

void TraceEvents::complete(int tid, const std::string& name, const char* category, double ts_us, double dur_us,
                           nlohmann::json args) {
  if (closed_ || !window_.overlaps(ts_us, ts_us + dur_us)) return;
  nlohmann::json e = {{"ph", "X"}, {"pid", kPid}, {"tid", tid}, {"name", name}, {"cat", category},
                      {"ts", ts_us},  {"dur", dur_us}};
  if (!args.is_null()) e["args"] = std::move(args);
  write(e, category);
}

void TraceEvents::instant(int tid, const std::string& name, const char* category, double ts_us, bool global) {
  if (closed_ || !window_.has_time(ts_us)) return;
  write({{"ph", "i"}, {"pid", kPid}, {"tid", tid}, {"name", name}, {"cat", category}, {"ts", ts_us},
         {"s", global ? "g" : "t"}},
        category);
}

}  // namespace lensvp::trace
