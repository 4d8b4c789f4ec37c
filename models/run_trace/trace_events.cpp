#include "run_trace/trace_events.h"

#include <cstdio>
#include <stdexcept>
#include <string>
#include <systemc>

namespace lensvp::trace {

namespace {
constexpr int kPid = 1;  // one board a run
constexpr std::uint64_t kHeader = 48, kClosing = 8;  // the object's opening and closing text
}

TraceEvents::TraceEvents(const std::string& path, TraceWindow window, std::string process_name,
                         std::uint64_t max_bytes)
    : file_(path), out_(file_.stream()), window_(window), bytes_(kHeader), max_bytes_(max_bytes), path_(path) {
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
  const std::string text = e.dump();
  bytes_ += text.size() + 2;  // (metadata: always written, counted against the bound)
  out_ << (first_ ? "" : ",\n") << text;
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
  if (truncated_) return;
  if (bytes_ + n + 2 + kClosing > max_bytes_) {  // the file stays valid JSON: the array is closed as usual
    truncated_ = true;
    const std::string m = "--timeline '" + path_ + "': the trace window's events passed " +
                          std::to_string(max_bytes_ / 1000000) +
                          " MB; the rest are left out (narrow --trace-window or raise --trace-max-mb)";
    SC_REPORT_WARNING("lensvp/trace", m.c_str());
    return;
  }
  bytes_ += n + 2;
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
