#include "run_trace/trace_events.h"

#include <cstdio>
#include <stdexcept>

namespace lensvp::trace {

namespace {
constexpr int kPid = 1;  // one board a run
}

TraceEvents::TraceEvents(const std::string& path, TraceWindow window, std::string process_name)
    : file_(path), out_(file_.stream()), window_(window) {
  out_ << "{\"displayTimeUnit\":\"ns\",\"traceEvents\":[\n";
  write({{"ph", "M"}, {"pid", kPid}, {"tid", 0}, {"name", "process_name"}, {"args", {{"name", process_name}}}},
        nullptr);
}

void TraceEvents::close() {
  if (closed_) return;
  closed_ = true;
  out_ << "\n]}\n";
  file_.finish();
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

void TraceEvents::write_raw(const char* text, std::size_t n, const char* category) {
  if (!first_) out_.write(",\n", 2);
  out_.write(text, std::streamsize(n));
  first_ = false;
  ++counts_[category];
}

void TraceEvents::complete(int tid, const std::string& name, const char* category, double ts_us, double dur_us,
                           const std::string& args) {
  if (closed_ || !window_.overlaps(ts_us, ts_us + dur_us)) return;
  char buf[512];
  int n = std::snprintf(buf, sizeof buf,
                        "{\"ph\":\"X\",\"pid\":%d,\"tid\":%d,\"name\":\"%s\",\"cat\":\"%s\",\"ts\":%.6f,\"dur\":%.6f%s%s}",
                        kPid, tid, name.c_str(), category, ts_us, dur_us, args.empty() ? "" : ",\"args\":", args.c_str());
  if (n < 0 || n >= int(sizeof buf)) throw std::logic_error("trace event too long: " + name);
  write_raw(buf, std::size_t(n), category);
}

void TraceEvents::instant(int tid, const std::string& name, const char* category, double ts_us, bool global) {
  if (closed_ || !window_.has_time(ts_us)) return;
  char buf[256];
  int n = std::snprintf(buf, sizeof buf,
                        "{\"ph\":\"i\",\"pid\":%d,\"tid\":%d,\"name\":\"%s\",\"cat\":\"%s\",\"ts\":%.6f,\"s\":\"%s\"}",
                        kPid, tid, name.c_str(), category, ts_us, global ? "g" : "t");
  if (n < 0 || n >= int(sizeof buf)) throw std::logic_error("trace event too long: " + name);
  write_raw(buf, std::size_t(n), category);
}

}  // namespace lensvp::trace
