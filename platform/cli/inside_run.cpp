#include "cli/inside_run.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>

#include "cli/checked_options.h"
#include "cli/commands.h"
#include "board/board.h"
#include "output_fifo/output_fifo.h"
#include "common/display_frames.h"
#include "frame_store/dram_banks.h"
#include "frame_store/frame_store.h"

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
  cmd.add_option("--vcd", o.vcd,
                 "VCD waveforms (GTKWave): hsync, vsync, read/write bank, line ready, underrun, the unit's line, FIFO "
                 "fill, irq, IRQ status, CPU running (bounded by --trace-window)");
  cmd.add_option("--itrace", o.itrace,
                 "rv32 image: one line per retired instruction - time, pc, bits, symbol+offset, disassembly, the "
                 "register written (bounded by --trace-window)");
  cmd.add_option("--coverage", o.coverage,
                 "rv32 image: the firmware's execution counts per source line, an lcov tracefile (genhtml renders it)");
  cmd.add_option("--trace-window", o.trace_window,
                 "what --timeline, --vcd and --itrace cover: T0:T1 simulated ms, or fA:B output frames (default f0:3)");
  cmd.add_option("--trace-max-mb", o.trace_max_mb,
                 "the most --timeline, --vcd and --itrace each write, MB: past it the rest of the window is left out, "
                 "said once and in the stats (truncated)")
      ->check(range(1.0, 1e6))
      ->capture_default_str();
}

// The board's view: where the line and frame figures come from, and the state between lines.
struct InsideRun::Line {
  const models::FrameStore* store = nullptr;
  double clock_ps = 1, pixel_us = 0;
  int width = 0, height = 0;
  std::function<std::uint64_t()> three_point;  // cumulative three-point pixels, when the unit counts them
  std::function<std::uint64_t()> reads, pixels;  // reads for displayed pixels / displayed pixels, cumulative
  std::function<int()> fifo_fill, buffer_rows;   // when the board has them
  models::OutputFifo* output_fifo = nullptr;     // with fifo_fill
  std::function<int()> dropped;
  std::function<sc_core::sc_time(int)> frame_start;
  models::FrameStore::BankStats prev[2]{};
  std::uint64_t prev_dram_read = 0, prev_dram_write = 0;  // the frame store's DRAM, kind ddr
  std::uint64_t prev_three_point = 0;
  // The frame in progress.
  int frame = -1;
  std::uint64_t frame_three_point = 0, frame_reads0 = 0, frame_pixels0 = 0, late_lines = 0;
  double worst_slack = std::numeric_limits<double>::infinity();
  // Timeline tracks.
  int t_source = 0, t_bank[2] = {0, 0}, t_conflict[2] = {0, 0}, t_unit = 0, t_display = 0, t_cpu = 0, t_bus = 0;
  // The raster, for the VCD's sync pulses: lines a frame, vsync lines, line period, hsync.
  int lines_per_frame = 0, vsync_lines = 0;
  sc_core::sc_time line_period, hsync_begin, hsync_len;
  std::function<std::int64_t()> irq_status;  // the board's interrupt status register, if it has one
  // VCD values (-1: not traced) and what was posted last.
  int s_hsync = -1, s_vsync = -1, s_read_bank = -1, s_write_bank = -1, s_ready = -1, s_underrun = -1, s_line = -1,
      s_fifo = -1, s_irq_status = -1, s_cpu = -1, s_irq = -1;
  // fifo_fill: the pixel-clock edge being gathered (-1: none yet), the fill at it, and the value
  // posted last.
  std::int64_t fifo_edge = -1, fifo_pending = 0, fifo_posted = 0;
  std::function<bool()> irq_pending;  // the interrupt line's level (status & mask)
  std::int64_t last_write_bank = -2, last_irq_status = -1;
  sc_core::sc_time handler_from;  // the firmware's wake (or the boot's start)
};

InsideRun::InsideRun(const InsideRunOptions& o) : o_(o) {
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
  if (!o_.vcd.empty()) vcd_path_ = trace::vcd_path(o_.vcd);  // (checked with the run's other outputs: check_run_outputs)
  if (!o_.series_frames.empty() && o_.series.empty() && o_.frame_series.empty())
    throw UsageError("--series-frames bounds --series / --frame-series: give one of them");
  if (!o_.trace_window.empty() && o_.timeline.empty() && o_.vcd.empty() && o_.itrace.empty())
    throw UsageError("--trace-window bounds --timeline / --vcd / --itrace: give one of them");
  if (!o_.itrace.empty() || !o_.coverage.empty()) firmware_ = std::make_unique<FirmwareViews>(o_.itrace, o_.coverage);
}

InsideRun::~InsideRun() = default;

namespace {
std::vector<std::string> line_columns(bool rc100, bool fifo, bool dram) {
  std::vector<std::string> c = {"frame",         "line",          "deadline_us",        "last_ready_us",
                                "slack_clocks",  "last_slack_clocks", "late_pixels",    "first_late_x",
                                "read_bank",     "source_frame"};
  for (int b = 0; b < 2; ++b)
    for (const char* k : {"reads", "writes", "bursts", "conflict_cycles"})
      c.push_back("bank" + std::to_string(b) + "_" + k);
  c.push_back(rc100 ? "three_point_pixels" : "line_buffer_rows");
  if (fifo)
    for (const char* k : {"fifo_fill", "fifo_fill_min", "fifo_fill_max"}) c.push_back(k);
  if (dram)
    for (const char* k : {"dram_read_bytes", "dram_write_bytes"}) c.push_back(k);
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

void InsideRun::attach(const platform::BoardView& b) {
  if (!any()) return;
  view_ = std::make_unique<Line>();
  Line& v = *view_;
  v.store = b.store;
  v.clock_ps = models::to_ps(b.core_clock.period());
  v.pixel_us = us(b.pixel_period);
  v.width = b.width, v.height = b.height;
  v.three_point = b.three_point;
  v.reads = b.reads;
  v.pixels = b.pixels;
  v.fifo_fill = b.fifo_fill;
  v.output_fifo = b.output_fifo;
  v.buffer_rows = b.buffer_rows;
  v.dropped = b.dropped;
  v.frame_start = b.frame_start;
  const bool unit_counts_three_point = bool(b.three_point);
  if (!o_.series.empty()) {
    lines_ = std::make_unique<trace::CsvTable>(o_.series, line_columns(unit_counts_three_point, bool(b.fifo_fill), b.store->dram() != nullptr));
    if (b.output_fifo) b.output_fifo->track_line_fill();
  }
  if (!o_.frame_series.empty())
    frames_ = std::make_unique<trace::CsvTable>(o_.frame_series, frame_columns(unit_counts_three_point));
  if (o_.quality) {
    if (b.exact_lens) {
      quality_ = std::make_unique<trace::QualityMeter>(*b.exact_lens, b.grey);
      trace::QualityMeter* q = quality_.get();
      if (b.k_latched) b.k_latched->attach([q](double k) { q->set_k(k); });  // the k this frame runs with
    } else {
      quality_note_ = b.no_reference_note;
    }
  }
  v.lines_per_frame = b.lines_per_frame, v.vsync_lines = b.vsync_lines;
  v.line_period = b.line_period;
  v.hsync_begin = b.hsync_begin;
  v.hsync_len = b.hsync_len;
  v.irq_status = b.irq_status;
  v.irq_pending = b.irq_pending;
  if (!o_.vcd.empty()) {
    vcd_ = std::make_unique<trace::SignalTrace>("vcd", vcd_path_, trace_window(),
                                                std::uint64_t(o_.trace_max_mb * 1e6));
    add_common_signals(bool(b.output_fifo));
    if (b.output_fifo) b.output_fifo->log_fill_changes();
    if (b.irq_status) v.s_irq_status = vcd_->add("irq_status", 4);
    if (b.cpu) {
      v.s_cpu = vcd_->add("cpu_running", 1, 1);
      v.s_irq = vcd_->add("irq", 1);
      vcd_->post_rises(*b.cpu->irq, v.s_irq);
    }
  }
  if (!o_.timeline.empty()) {
    timeline_ = std::make_unique<trace::TraceEvents>(o_.timeline, trace_window(), b.name,
                                                     std::uint64_t(o_.trace_max_mb * 1e6));
    v.t_source = timeline_->track(b.source_track);
    v.t_unit = timeline_->track(b.unit_track);
    for (int k = 0; k < 2; ++k) {
      v.t_bank[k] = timeline_->track("frame store bank " + std::to_string(k) + " SRAM port");
      v.t_conflict[k] = timeline_->track("frame store bank " + std::to_string(k) + " conflicts");
    }
    v.t_display = timeline_->track(b.display_track);
    if (b.cpu) {
      v.t_cpu = timeline_->track(b.cpu->track);
      v.t_bus = timeline_->track("router (control bus)");
    }
  }
  hook(*b.store, *b.display);
  if (b.cpu) hook_firmware(*b.cpu);
  if (firmware_) {
    if (!b.cpu) throw UsageError(std::string(o_.itrace.empty() ? "--coverage" : "--itrace") + " needs the rv32 image: --firmware [FILE.elf]");
    const trace::TraceWindow w = trace_window();
    firmware_->attach(*b.cpu, w.t0_us, w.t1_us, std::uint64_t(o_.trace_max_mb * 1e6));
  }
}

trace::TraceWindow InsideRun::trace_window() const {
  trace::TraceWindow w = trace_window_ ? *trace_window_ : trace::TraceWindow{};
  if (!trace_window_) w.last_frame = kDefaultTraceFrames - 1;
  if (w.first_frame > 0 || w.last_frame < std::numeric_limits<int>::max())  // frames: to times
    w.t0_us = us(view_->frame_start(w.first_frame)), w.t1_us = us(view_->frame_start(w.last_frame + 1));
  return w;
}

// A frame's sync pulses, from its raster (active high): vsync over its first vsync_lines lines,
// hsync in each line's blanking after the front porch.
void InsideRun::post_sync(int frame) {
  Line& v = *view_;
  const sc_core::sc_time f0 = v.frame_start(frame);
  vcd_->post(v.s_vsync, f0, 1);
  vcd_->post(v.s_vsync, f0 + v.line_period * double(v.vsync_lines), 0);
  for (int y = 0; y < v.lines_per_frame; ++y) {
    const sc_core::sc_time h = f0 + v.line_period * double(y) + v.hsync_begin;
    vcd_->post(v.s_hsync, h, 1);
    vcd_->post(v.s_hsync, h + v.hsync_len, 0);
  }
}

// The FIFO's occupancy as a fill counter clocked by the pixel clock shows it: at each pixel-clock
// edge (the display's reads are on them), the pixels held after every write and read up to that
// edge, posted only when it differs from the value before.  At most one change a pixel clock:
// bounded by the raster, and by --trace-max-mb as every trace.
void InsideRun::post_fifo_fill() {
  Line& v = *view_;
  const double pixel_ps = v.pixel_us * 1e6;
  trace::SignalTrace& s = *vcd_;
  auto flush = [&] {
    if (v.fifo_edge >= 0 && v.fifo_pending != v.fifo_posted)
      s.post(v.s_fifo, models::from_ps(double(v.fifo_edge) * pixel_ps), v.fifo_pending), v.fifo_posted = v.fifo_pending;
  };
  for (const models::OutputFifo::FillChange& c : v.output_fifo->take_fill_changes()) {
    // The edge at or after the change (a read at an edge, within rounding, is on it).
    const auto edge = std::int64_t(std::ceil(models::to_ps(c.at) / pixel_ps - 1e-6));
    if (edge != v.fifo_edge) flush(), v.fifo_edge = edge;
    v.fifo_pending = c.fill;
  }
}

void InsideRun::add_common_signals(bool fifo) {
  Line& v = *view_;
  trace::SignalTrace& t = *vcd_;
  v.s_hsync = t.add("hsync", 1);
  v.s_vsync = t.add("vsync", 1);
  v.s_read_bank = t.add("read_bank", 1);
  v.s_write_bank = t.add("write_bank", 2);  // 2: none (vsync swap: both banks held)
  v.s_ready = t.add("line_ready", 1);
  v.s_underrun = t.add("underrun", 1);
  v.s_line = t.add("unit_line", 11);
  if (fifo) v.s_fifo = t.add("fifo_fill", 21);
  post_sync(0);
}

void InsideRun::hook_firmware(const platform::CpuProbes& cpu) {
  Line& v = *view_;
  trace::TraceEvents* t = timeline_.get();
  trace::SignalTrace* s = vcd_.get();
  // The handler: from the interrupt to the end of the firmware's service (the host firmware's
  // ISR; the rv32 core from its wake to its next wfi); the boot until the first.
  auto state = [t, s, &v](bool running, sc_core::sc_time at) {
    if (s) {
      s->post(v.s_cpu, at, running);
      // The handler's view of the interrupts: pending bits at entry and after it cleared them;
      // the line falls when the handler has cleared the last pending source.
      s->post(v.s_irq_status, at, v.irq_status());
      if (!running && !v.irq_pending()) s->post(v.s_irq, at, 0);
    }
    if (running) {
      v.handler_from = at;
    } else if (t) {
      const bool boot = v.handler_from == sc_core::SC_ZERO_TIME;
      t->complete(v.t_cpu, boot ? "boot" : "interrupt handler", boot ? "boot" : "handler", us(v.handler_from),
                  us(at) - us(v.handler_from));
    }
  };
  auto access = [t, &v](sc_core::sc_time at, sc_core::sc_time done, bool write, std::uint32_t addr,
                        std::uint32_t value) {
    if (!t) return;
    char name[32];
    std::snprintf(name, sizeof name, "%c 0x%08x", write ? 'W' : 'R', unsigned(addr));
    char val[32];
    std::snprintf(val, sizeof val, "{\"value\":\"0x%08x\"}", unsigned(value));
    const double a = us(at), d = us(done) - a;
    t->complete(v.t_cpu, name, "cpu_access", a, d, val);
    t->complete(v.t_bus, name, "bus_transaction", a, d, val);
  };
  cpu.access->attach(access);
  cpu.state->attach(state);  // (the host firmware's first exit: the end of the boot)
}

void InsideRun::hook(models::FrameStore& store, models::DisplayFrames& display) {
  Line& v = *view_;
  if (quality_) {
    trace::QualityMeter* q = quality_.get();
    const int w = v.width, h = v.height;
    models::FrameStore* s = &store;
    store.on_input_frame.attach([q, s, w, h](int bank, int id) { q->keep_input(id, s->bank_data(bank), w, h, s->channels()); });
  }
  if (timeline_) {
    trace::TraceEvents* t = timeline_.get();
    const double cycle_us = v.clock_ps * 1e-6;
    store.attach_burst_probe([t, &v, cycle_us](int bank, const models::SramPort::Burst& b) {
      const double begin = us(b.begin), dur = us(b.end) - begin;
      const bool write = b.initiator == models::FrameStore::kDecoder;
      char args[64];
      std::snprintf(args, sizeof args, "{\"cycles\":%lld,\"bank\":%d}", std::llround(dur / cycle_us), bank);
      t->complete(v.t_bank[bank], write ? "write" : "read", bank ? "bank1_burst" : "bank0_burst", begin, dur, args);
      t->complete(write ? v.t_source : v.t_unit, write ? "write" : "read", write ? "write_burst" : "read_burst", begin,
                  dur, args);
      if (b.foreign_wait > sc_core::SC_ZERO_TIME)
        t->complete(v.t_conflict[bank], write ? "write waits for the read side" : "read waits for the writer",
                    bank ? "bank1_conflict" : "bank0_conflict", us(b.begin - b.foreign_wait), us(b.foreign_wait),
                    "{\"cycles\":" + std::to_string(std::llround(us(b.foreign_wait) / cycle_us)) +
                        ",\"asked_us\":" + std::to_string(us(b.asked)) + "}");
    });
  }
  display.on_line.attach([this](const models::ShownLine& l) {
    Line& v = *view_;
    if (l.frame != v.frame) {  // the frame's first line: its counters start here
      v.frame = l.frame;
      v.frame_three_point = 0, v.late_lines = 0;
      v.worst_slack = std::numeric_limits<double>::infinity();
      if (timeline_) timeline_->instant(v.t_display, "vsync", "vsync", us(v.frame_start(l.frame)), true);
      if (vcd_) post_sync(l.frame + 1);  // ahead of time: the kernel is past this frame's vsync by now
    }
    if (vcd_) {
      trace::SignalTrace& s = *vcd_;
      const sc_core::sc_time pixel(v.pixel_us, sc_core::SC_US), end = l.last_deadline + pixel;
      s.post(v.s_line, l.first_ready, l.row);
      s.post(v.s_read_bank, l.first_ready, l.bank);
      const std::int64_t wb = v.store->write_bank() < 0 ? 2 : v.store->write_bank();
      if (wb != v.last_write_bank) s.post(v.s_write_bank, l.first_ready, wb), v.last_write_bank = wb;
      s.post(v.s_ready, l.last_ready, 1);
      s.post(v.s_ready, std::max(end, l.last_ready + pixel), 0);  // (a late line: one pixel wide)
      if (l.late) {
        s.post(v.s_underrun, l.first_deadline + sc_core::sc_time(l.first_late * v.pixel_us, sc_core::SC_US), 1);
        s.post(v.s_underrun, end, 0);
      }
      if (v.s_fifo >= 0) post_fifo_fill();
      if (v.irq_status && v.s_cpu < 0) {  // no firmware: nobody clears them; sampled a line
        const std::int64_t st = v.irq_status();
        if (st != v.last_irq_status) s.post(v.s_irq_status, l.first_deadline, st), v.last_irq_status = st;
      }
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
      if (v.fifo_fill) {
        const auto [least, most] = v.output_fifo->line_fill_range();
        t.cell(std::int64_t(v.fifo_fill())).cell(std::int64_t(least)).cell(std::int64_t(most));
      }
      if (const models::DramBanks* d = v.store->dram()) {
        t.cell(std::int64_t(d->requested_read_bytes() - v.prev_dram_read));
        t.cell(std::int64_t(d->requested_write_bytes() - v.prev_dram_write));
      }
      t.end_row();
    }
    v.prev[0] = now[0], v.prev[1] = now[1];
    if (const models::DramBanks* d = v.store->dram())
      v.prev_dram_read = d->requested_read_bytes(), v.prev_dram_write = d->requested_write_bytes();
    if (timeline_) {
      const double begin = us(l.first_deadline), dur = us(l.last_deadline) + v.pixel_us - begin;
      char args[128];
      std::snprintf(args, sizeof args, "{\"frame\":%d,\"late_pixels\":%llu,\"slack_clocks\":%.6g}", l.frame,
                    (unsigned long long)l.late, slack);
      timeline_->complete(v.t_display, "line " + std::to_string(l.row), "line", begin, dur, args);
      if (l.late) timeline_->instant(v.t_display, "underrun", "underrun", begin + l.first_late * v.pixel_us);
    }
  });
  display.on_frame_shown.attach([this](const models::DisplayedFrame& f, const cv::Mat& image) {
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
  });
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
  if (vcd_) t["vcd"] = {{"file", vcd_path_}, {"changes", vcd_->changes()}, {"truncated", vcd_->truncated()}};
  if (timeline_) {
    const trace::TraceWindow& w = timeline_->window();
    t["timeline"] = {{"file", o_.timeline}, {"t0_us", w.t0_us}, {"t1_us", std::isfinite(w.t1_us) ? nlohmann::json(w.t1_us) : nlohmann::json(nullptr)},
                     {"events", timeline_->counts()}, {"truncated", timeline_->truncated()}};
  }
  // Every trace flushed, closed and checked first, then all put in place: one that cannot be
  // written (a full disk, a file-size limit, /dev/full) leaves none written and fails the run.
  if (firmware_) firmware_->finish(t, j);
  const char* option = "";
  try {
    if (lines_) option = "--series", lines_->finish();
    if (frames_) option = "--frame-series", frames_->finish();
    if (timeline_) option = "--timeline", timeline_->close();
    if (lines_) option = "--series", lines_->commit();
    if (frames_) option = "--frame-series", frames_->commit();
    if (timeline_) option = "--timeline", timeline_->commit();
    if (vcd_) option = "--vcd", vcd_->commit();
    if (firmware_) firmware_->commit();
  } catch (const std::runtime_error& e) {
    lines_.reset(), frames_.reset(), timeline_.reset();
    throw UsageError(std::string(option) + ": " + e.what());
  }
  lines_.reset();
  frames_.reset();
  if (!t.empty()) j["traces"] = t;
}

}  // namespace lensvp::cli
