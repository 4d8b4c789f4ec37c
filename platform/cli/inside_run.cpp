#include "cli/inside_run.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>

#include "cli/commands.h"
#include "hd720/hd720.h"
#include "rc100/rc100.h"

namespace lensvp::cli {

namespace {

double us(const sc_core::sc_time& t) { return t.to_seconds() * 1e6; }

// "A:B" with A <= B (numbers); false if it is not.
bool parse_range(const std::string& s, double& a, double& b) {
  const auto colon = s.find(':');
  if (colon == std::string::npos) return false;
  try {
    std::size_t n = 0;
    const std::string lo = s.substr(0, colon), hi = s.substr(colon + 1);
    a = std::stod(lo, &n);
    if (n != lo.size()) return false;
    b = std::stod(hi, &n);
    if (n != hi.size()) return false;
  } catch (const std::exception&) {
    return false;
  }
  return std::isfinite(a) && std::isfinite(b) && a >= 0 && a <= b;
}

void check_new(const std::string& path, bool force) {
  if (!path.empty() && !force && std::filesystem::exists(path))
    throw UsageError("'" + path + "' exists; pass --force to overwrite it");
}

}  // namespace

void add_inside_run_options(CLI::App& cmd, InsideRunOptions& o) {
  cmd.add_option("--series", o.series,
                 "CSV, one row an output line: slack of its pixels against their display times, late pixels, "
                 "frame-store bursts per bank, FIFO fill (bounded by --series-frames)");
  cmd.add_option("--frame-series", o.frame_series,
                 "CSV, one row an output frame: underruns, torn, source, dropped, reads/pixel, PSNR against the "
                 "float reference (implies --quality)");
  cmd.add_option("--series-frames", o.series_frames, "output frames A:B the series cover (default 0:599)");
  cmd.add_flag("--quality", o.quality,
               "PSNR and max error of every displayed frame against cv::remap on the exact mapping (in --stats)");
  cmd.add_option("--timeline", o.timeline,
                 "Chrome/Perfetto trace-event JSON: frame-store bursts per initiator and bank port, conflicts, output "
                 "lines, vsync (bounded by --trace-window)");
  cmd.add_option("--trace-window", o.trace_window,
                 "what --timeline covers: T0:T1 simulated ms, or fA:B output frames (default f0:3)");
}

// The board's view: where the line and frame figures come from, and the state between lines.
struct InsideRun::Line {
  const models::FrameStore* store = nullptr;
  double clock_ps = 1, pixel_us = 0;
  int width = 0, height = 0;
  std::function<std::uint64_t()> three_point;  // rc100: cumulative three-point pixels
  std::function<std::uint64_t()> reads, pixels;  // reads for displayed pixels / displayed pixels, cumulative
  std::function<int()> fifo_fill, buffer_rows;   // when the board has them
  std::function<int()> dropped;
  std::function<sc_core::sc_time(int)> frame_start;
  models::FrameStore::BankStats prev[2]{};
  std::uint64_t prev_three_point = 0;
  // The frame in progress.
  int frame = -1;
  std::uint64_t frame_three_point = 0, frame_reads0 = 0, frame_pixels0 = 0, late_lines = 0;
  double worst_slack = std::numeric_limits<double>::infinity();
  // Timeline tracks.
  int t_source = 0, t_bank[2] = {0, 0}, t_conflict[2] = {0, 0}, t_unit = 0, t_display = 0;
};

InsideRun::InsideRun(const InsideRunOptions& o, bool force) : o_(o) {
  if (!o_.frame_series.empty()) o_.quality = true;
  series_window_.last_frame = kDefaultSeriesFrames - 1;
  if (!o_.series_frames.empty()) {
    double a = 0, b = 0;
    if (!parse_range(o_.series_frames, a, b) || a != std::floor(a) || b != std::floor(b) || b > 1e9)
      throw UsageError("--series-frames '" + o_.series_frames +
                       "' is not A:B, output frames 0 <= A <= B (e.g. --series-frames 0:59)");
    series_window_.first_frame = int(a), series_window_.last_frame = int(b);
  }
  if (!o_.trace_window.empty()) {
    const bool frames = o_.trace_window[0] == 'f';
    double a = 0, b = 0;
    if (!parse_range(frames ? o_.trace_window.substr(1) : o_.trace_window, a, b) ||
        (frames && (a != std::floor(a) || b != std::floor(b) || b > 1e9)))
      throw UsageError("--trace-window '" + o_.trace_window +
                       "' is not T0:T1 (simulated ms, 0 <= T0 <= T1) or fA:B (output frames), e.g. 0:50 or f2:3");
    trace::TraceWindow w;
    if (frames) w.first_frame = int(a), w.last_frame = int(b);
    else w.t0_us = a * 1e3, w.t1_us = b * 1e3;
    trace_window_ = w;
  }
  for (const std::string* f : {&o_.series, &o_.frame_series, &o_.timeline}) check_new(*f, force);
  if (!o_.series_frames.empty() && o_.series.empty() && o_.frame_series.empty())
    throw UsageError("--series-frames bounds --series / --frame-series: give one of them");
  if (!o_.trace_window.empty() && o_.timeline.empty()) throw UsageError("--trace-window bounds --timeline: give it");
}

InsideRun::~InsideRun() = default;

namespace {
std::vector<std::string> line_columns(bool rc100, bool fifo) {
  std::vector<std::string> c = {"frame",         "line",          "deadline_us",        "last_ready_us",
                                "slack_clocks",  "last_slack_clocks", "late_pixels",    "first_late_x",
                                "read_bank",     "source_frame"};
  for (int b = 0; b < 2; ++b)
    for (const char* k : {"reads", "writes", "bursts", "conflict_cycles"})
      c.push_back("bank" + std::to_string(b) + "_" + k);
  c.push_back(rc100 ? "three_point_pixels" : "line_buffer_rows");
  if (fifo) c.push_back("fifo_fill");
  return c;
}
std::vector<std::string> frame_columns(bool rc100) {
  std::vector<std::string> c = {"frame",          "underruns",     "late_lines",      "worst_slack_clocks", "torn",
                                "source_frame",   "dropped_input_frames", "reads_per_pixel"};
  if (rc100) c.push_back("three_point_pixels");
  c.push_back("psnr_db");
  c.push_back("max_abs_error");
  return c;
}
}  // namespace

void InsideRun::attach(platform::Rc100& b) {
  if (!any()) return;
  view_ = std::make_unique<Line>();
  Line& v = *view_;
  v.store = &b.frame_store;
  v.clock_ps = b.core_clock.period().to_seconds() * 1e12;
  v.pixel_us = us(b.vga.pixel_clock.period());
  v.width = platform::Rc100::kWidth, v.height = platform::Rc100::kHeight;
  const platform::Rc100* board = &b;
  v.three_point = [board] { return board->interp.counters().three_point_pixels; };
  v.reads = [board] { return board->interp.counters().framestore_reads; };
  v.pixels = [board] { return board->interp.counters().output_pixels; };
  if (b.fifo) v.fifo_fill = [board] { return board->fifo->line_fill(); };
  v.dropped = [board] { return board->decoder.frames_dropped(); };
  const models::VgaTiming vga = b.vga;
  v.frame_start = [vga](int f) { return vga.frame_start(f); };
  if (!o_.series.empty()) lines_ = std::make_unique<trace::CsvTable>(o_.series, line_columns(true, bool(b.fifo)));
  if (!o_.frame_series.empty()) frames_ = std::make_unique<trace::CsvTable>(o_.frame_series, frame_columns(true));
  if (o_.quality) {
    core::CorrectionConfig lens = b.cfg.correction;
    quality_ = std::make_unique<trace::QualityMeter>(lens);
    auto latched = b.pipeline.on_latch;
    trace::QualityMeter* q = quality_.get();
    b.pipeline.on_latch = [latched, q](const models::ControlRegs::Config& r) {
      if (latched) latched(r);
      q->set_k(r.k_q16 / 65536.0);  // the k this frame runs with (keys step it)
    };
  }
  if (!o_.timeline.empty()) {
    trace::TraceWindow w = trace_window_ ? *trace_window_ : trace::TraceWindow{};
    if (!trace_window_) w.last_frame = kDefaultTraceFrames - 1;
    if (w.first_frame > 0 || w.last_frame < std::numeric_limits<int>::max())  // frames: to times
      w.t0_us = us(vga.frame_start(w.first_frame)), w.t1_us = us(vga.frame_start(w.last_frame + 1));
    timeline_ = std::make_unique<trace::TraceEvents>(o_.timeline, w, "rc100");
    v.t_source = timeline_->track("PAL decoder (frame-store write port)");
    v.t_unit = timeline_->track("interpolation unit (frame-store read port)");
    for (int k = 0; k < 2; ++k) {
      v.t_bank[k] = timeline_->track("frame store bank " + std::to_string(k) + " SRAM port");
      v.t_conflict[k] = timeline_->track("frame store bank " + std::to_string(k) + " conflicts");
    }
    v.t_display = timeline_->track(b.fifo ? "VGA DAC (through the output FIFO)" : "VGA DAC");
  }
  hook(b.frame_store, b.dac.display());
}

void InsideRun::attach(platform::Hd720& b, bool exact_mapping) {
  if (!any()) return;
  view_ = std::make_unique<Line>();
  Line& v = *view_;
  v.store = &b.frame_store;
  v.clock_ps = b.fpga_clock.period().to_seconds() * 1e12;
  v.pixel_us = us(b.video.pixel_clock.period());
  v.width = platform::Hd720::kWidth, v.height = platform::Hd720::kHeight;
  const platform::Hd720* board = &b;
  // Frame-store read cycles (the line-buffer fills) for the pixels shown.
  v.reads = [board] {
    return board->frame_store.bank_stats(0).read_cycles + board->frame_store.bank_stats(1).read_cycles;
  };
  v.pixels = [board] { return board->unit.rows_out() * std::uint64_t(platform::Hd720::kWidth); };
  if (b.fifo) v.fifo_fill = [board] { return board->fifo->line_fill(); };
  v.buffer_rows = [board] { return board->unit.line_buffer_rows(); };
  v.dropped = [board] { return board->source.frames_dropped(); };
  const models::Hd720Timing video = b.video;
  v.frame_start = [video](int f) { return video.frame_start(f); };
  if (!o_.series.empty()) lines_ = std::make_unique<trace::CsvTable>(o_.series, line_columns(false, bool(b.fifo)));
  if (!o_.frame_series.empty()) frames_ = std::make_unique<trace::CsvTable>(o_.frame_series, frame_columns(false));
  if (o_.quality) {
    if (exact_mapping)
      quality_ = std::make_unique<trace::QualityMeter>(platform::hd720_lens(b.cfg), b.cfg.channels == 1);
    else quality_note_ = "no exact mapping with --mesh: nothing to compare against";
  }
  if (!o_.timeline.empty()) {
    trace::TraceWindow w = trace_window_ ? *trace_window_ : trace::TraceWindow{};
    if (!trace_window_) w.last_frame = kDefaultTraceFrames - 1;
    if (w.first_frame > 0 || w.last_frame < std::numeric_limits<int>::max())
      w.t0_us = us(video.frame_start(w.first_frame)), w.t1_us = us(video.frame_start(w.last_frame + 1));
    timeline_ = std::make_unique<trace::TraceEvents>(o_.timeline, w, "hd720");
    v.t_source = timeline_->track("720p source (frame-store write port)");
    v.t_unit = timeline_->track("resampling unit (frame-store read port: line-buffer fills)");
    for (int k = 0; k < 2; ++k) {
      v.t_bank[k] = timeline_->track("frame store bank " + std::to_string(k) + " SRAM port");
      v.t_conflict[k] = timeline_->track("frame store bank " + std::to_string(k) + " conflicts");
    }
    v.t_display = timeline_->track(b.fifo ? "720p sink (through the output FIFO)" : "720p sink");
  }
  hook(b.frame_store, b.sink.display());
}

void InsideRun::hook(models::FrameStore& store, models::DisplayFrames& display) {
  Line& v = *view_;
  if (quality_) {
    trace::QualityMeter* q = quality_.get();
    const int w = v.width, h = v.height;
    models::FrameStore* s = &store;
    store.on_input_frame = [q, s, w, h](int bank, int id) { q->keep_input(id, s->bank_data(bank), w, h, s->channels()); };
  }
  if (timeline_) {
    trace::TraceEvents* t = timeline_.get();
    const double cycle_us = v.clock_ps * 1e-6;
    store.set_burst_probe([t, &v, cycle_us](int bank, const models::SramPort::Burst& b) {
      const double begin = us(b.begin), dur = us(b.end) - begin;
      const bool write = b.initiator == models::FrameStore::kDecoder;
      const nlohmann::json args = {{"cycles", std::llround(dur / cycle_us)}, {"bank", bank}};
      t->complete(v.t_bank[bank], write ? "write" : "read", bank ? "bank1_burst" : "bank0_burst", begin, dur, args);
      t->complete(write ? v.t_source : v.t_unit, write ? "write" : "read", write ? "write_burst" : "read_burst", begin,
                  dur, args);
      if (b.foreign_wait > sc_core::SC_ZERO_TIME)
        t->complete(v.t_conflict[bank], write ? "write waits for the read side" : "read waits for the writer",
                    bank ? "bank1_conflict" : "bank0_conflict", us(b.begin - b.foreign_wait), us(b.foreign_wait),
                    {{"cycles", std::llround(us(b.foreign_wait) / cycle_us)}, {"asked_us", us(b.asked)}});
    });
  }
  display.on_line = [this](const models::ShownLine& l) {
    Line& v = *view_;
    if (l.frame != v.frame) {  // the frame's first line: its counters start here
      v.frame = l.frame;
      v.frame_three_point = 0, v.late_lines = 0;
      v.worst_slack = std::numeric_limits<double>::infinity();
      if (timeline_) timeline_->instant(v.t_display, "vsync", "vsync", us(v.frame_start(l.frame)), true);
    }
    models::FrameStore::BankStats now[2] = {v.store->bank_stats(0), v.store->bank_stats(1)};
    const std::uint64_t tp = v.three_point ? v.three_point() : 0;
    const std::uint64_t line_tp = tp - v.prev_three_point;
    v.prev_three_point = tp;
    v.frame_three_point += line_tp;
    const double slack = l.worst_slack_ps / v.clock_ps;
    v.worst_slack = std::min(v.worst_slack, slack);
    v.late_lines += l.late > 0;
    if (lines_ && series_window_.has_frame(l.frame)) {
      trace::CsvTable& t = *lines_;
      t.cell(std::int64_t(l.frame)).cell(std::int64_t(l.row)).cell(us(l.last_deadline)).cell(us(l.last_ready));
      t.cell(slack).cell(l.last_slack_ps / v.clock_ps).cell(std::int64_t(l.late)).cell(std::int64_t(l.first_late));
      t.cell(std::int64_t(l.bank)).cell(std::int64_t(l.source_frame));
      for (int k = 0; k < 2; ++k) {
        const auto &a = v.prev[k], &b = now[k];
        t.cell(std::int64_t(b.read_cycles - a.read_cycles)).cell(std::int64_t(b.write_cycles - a.write_cycles));
        t.cell(std::int64_t(b.read_bursts + b.write_bursts - a.read_bursts - a.write_bursts));
        t.cell(std::int64_t(b.conflict_cycles - a.conflict_cycles));
      }
      t.cell(std::int64_t(v.three_point ? std::int64_t(line_tp) : std::int64_t(v.buffer_rows())));
      if (v.fifo_fill) t.cell(std::int64_t(v.fifo_fill()));
      t.end_row();
    }
    v.prev[0] = now[0], v.prev[1] = now[1];
    if (timeline_) {
      const double begin = us(l.first_deadline), dur = us(l.last_deadline) + v.pixel_us - begin;
      timeline_->complete(v.t_display, "line " + std::to_string(l.row), "line", begin, dur,
                          {{"frame", l.frame}, {"late_pixels", l.late}, {"slack_clocks", slack}});
      if (l.late) timeline_->instant(v.t_display, "underrun", "underrun", begin + l.first_late * v.pixel_us);
    }
  };
  display.on_frame_shown = [this](const models::DisplayedFrame& f, const cv::Mat& image) {
    Line& v = *view_;
    std::optional<trace::FrameQuality> q;
    if (quality_) q = quality_->measure(f.frame, f.source_frame, image);
    const std::uint64_t reads = v.reads(), pixels = v.pixels();
    if (frames_ && series_window_.has_frame(f.frame)) {
      trace::CsvTable& t = *frames_;
      const bool lines_seen = v.frame == f.frame;
      t.cell(std::int64_t(f.frame)).cell(std::int64_t(f.underruns)).cell(std::int64_t(lines_seen ? v.late_lines : 0));
      if (lines_seen) t.cell(v.worst_slack);
      else t.empty();
      t.cell(std::int64_t(f.torn)).cell(std::int64_t(f.source_frame)).cell(std::int64_t(v.dropped()));
      if (pixels > v.frame_pixels0) t.cell(double(reads - v.frame_reads0) / double(pixels - v.frame_pixels0));
      else t.empty();
      if (v.three_point) t.cell(std::int64_t(lines_seen ? v.frame_three_point : 0));
      if (q) t.cell(q->psnr_db).cell(std::int64_t(q->max_abs_error));
      else t.empty().empty();
      t.end_row();
    }
    v.frame_reads0 = reads, v.frame_pixels0 = pixels;
  };
}

void InsideRun::finish(nlohmann::json& j) {
  if (!any()) return;
  if (o_.quality) {
    nlohmann::json q;
    if (quality_) {
      const trace::QualityMeter& m = *quality_;
      q["frames_measured"] = m.frames();
      q["psnr_db_mean"] = m.frames() ? nlohmann::json(m.mean_psnr_db()) : nlohmann::json(nullptr);
      q["psnr_db_worst"] = m.frames() ? nlohmann::json(m.worst_psnr_db()) : nlohmann::json(nullptr);
      q["worst_frame"] = m.worst_frame();
      q["max_abs_error_worst"] = m.worst_max_abs_error();
      q["reference"] = "cv::remap INTER_LINEAR on the exact mapping";
    } else {
      q["frames_measured"] = 0;
      q["note"] = quality_note_;
    }
    j["quality"] = q;
  }
  nlohmann::json t;
  if (lines_)
    t["series"] = {{"file", lines_->path()}, {"rows", lines_->rows()},
                   {"first_frame", series_window_.first_frame}, {"last_frame", series_window_.last_frame}};
  if (frames_) t["frame_series"] = {{"file", frames_->path()}, {"rows", frames_->rows()}};
  if (timeline_) {
    const trace::TraceWindow& w = timeline_->window();
    t["timeline"] = {{"file", o_.timeline}, {"t0_us", w.t0_us}, {"t1_us", std::isfinite(w.t1_us) ? nlohmann::json(w.t1_us) : nlohmann::json(nullptr)},
                     {"events", timeline_->counts()}};
    timeline_->close();
  }
  lines_.reset();
  frames_.reset();
  if (!t.empty()) j["traces"] = t;
}

}  // namespace lensvp::cli
