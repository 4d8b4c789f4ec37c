// The 720p board as `lensvp run` sees it: its parameters, its configuration from them, its
// probes for the views inside a run, its --stats and summary (with the 2010 paper's
// configuration costed the way this board is).
#include <iomanip>
#include <sstream>

#include "board/board_params.h"
#include "board/report.h"
#include "board/resources_json.h"
#include "hd720/hd720.h"
#include "resampler_core/mesh.h"

namespace lensvp::platform {

namespace {

// The paper's configuration (2010 Table 2: 20 of 40 blocks for a 256x1024 grey image),
// costed the way this board is.
nlohmann::json paper_configuration(const models::BramDevice& dev) {
  const models::BramBudget p = models::paper_bram_budget(dev);
  return {{"image", "256x1024 grey"}, {"line_buffer", p.line_buffer}, {"mesh", p.mesh}, {"fir_bank", p.fir_bank},
          {"total", p.total()}, {"paper_total", 20}};
}

// N (both units) or V,H; each unit needs at least one, and more than its products a pixel
// (vertical: 2 samples x taps, horizontal: taps) would stand idle.
void read_multipliers(const std::string& text, int taps, Hd720Config& c) {
  if (text.empty()) return;
  int v = 0, h = 0;
  char sep = 0, junk = 0;
  std::istringstream in(text);
  const bool pair = text.find(',') != std::string::npos;
  bool ok = pair ? bool(in >> v >> sep >> h) && sep == ',' : bool(in >> v);
  if (!pair) h = v;
  ok = ok && !(in >> junk) && v >= 1 && v <= 2 * taps && h >= 1 && h <= taps;
  if (!ok)
    throw std::invalid_argument("--multipliers '" + text + "' is not N or V,H with 1 <= V <= " +
                                std::to_string(2 * taps) + " (vertical, per channel) and 1 <= H <= " +
                                std::to_string(taps) + " (horizontal) for " + std::to_string(taps) + " taps");
  c.v_multipliers = v, c.h_multipliers = h;
}

}  // namespace

params::ParamTree hd720_params() {
  params::ParamTree t;
  declare_run_params(t, 105.0, "FPGA clock (SRAM ports, line buffer, resampling unit): the paper's 105 MHz");
  models::FrameSource::declare_params(t, "input");
  t.alias("input.file", "--input");
  t.alias("input.ahead", "--input-ahead");
  params::Param& fps = t.integer("video.fps", 50, 60, 50, "frames/s", "source and sink frame rate (SMPTE 296M 720p)");
  fps.choices = {"50", "60"};
  t.alias("video.fps", "--fps");
  t.text("lens.mesh", "", "displacement mesh file instead of the barrel model (\"\": the barrel model)").is_path = true;
  t.alias("lens.mesh", "--mesh");
  declare_lens_params(t, resampler::kDefaultBarrelK, Hd720::kWidth, Hd720::kHeight);
  models::LineBuffer::declare_params(t, "line_buffer");
  t.alias("line_buffer.lines", "--line-buffer");
  models::ResamplingUnit::declare_params(t, "unit");
  t.alias("unit.taps", "--taps");
  t.alias("unit.phases", "--phases");
  t.alias("unit.window", "--window");
  t.alias("unit.multipliers", "--multipliers");
  t.alias("unit.channels", "--channels");
  models::OutputFifo::declare_params(t, "output_fifo", Hd720Config::kDefaultOutputFifo);
  t.alias("output_fifo.depth", "--output-fifo");
  models::FrameStore::declare_params(t, "frame_store");
  t.alias("frame_store.swap", "--swap");
  return t;
}

Hd720Config hd720_config(const params::ParamSet& p, const RunContext& run) {
  Hd720Config c;
  c.input = p.text("input.file");
  c.input_ahead = int(p.integer("input.ahead"));
  c.frames = int(p.integer("run.frames"));
  c.fps = int(p.integer("video.fps"));
  c.mesh_file = p.text("lens.mesh");
  if (!c.mesh_file.empty() && (p.given("lens.k") || p.given("lens.centre")))
    throw std::invalid_argument("--mesh describes the lens: give it without --k / --centre");
  if (!c.mesh_file.empty() && p.given("lens.norm"))
    throw std::invalid_argument("--mesh describes the lens: give it without --norm");
  const core::CorrectionConfig lens = lens_from_params(p, Hd720::kWidth, Hd720::kHeight);
  c.k = lens.k, c.centre_x = lens.centre_x, c.centre_y = lens.centre_y, c.norm = lens.norm;
  c.clock_mhz = p.real("clock.core_mhz");
  c.output_fifo = int(p.integer("output_fifo.depth"));
  c.line_buffer_lines = int(p.integer("line_buffer.lines"));
  c.taps = int(p.integer("unit.taps"));
  c.phases = int(p.integer("unit.phases"));
  c.window = resampler::window_from_string(p.text("unit.window"));
  c.channels = int(p.integer("unit.channels"));
  read_multipliers(p.text("unit.multipliers"), c.taps, c);
  c.swap = models::swap_policy_from_string(p.text("frame_store.swap"));
  c.out_dir = run.out_dir;
  return c;
}

BoardInfo hd720_board_info() {
  BoardInfo i;
  i.name = "hd720";
  i.description = "720p fine resampler (Pribyl & Zemcik 2010): 720p50/60 in and out, Virtex-II XC2V1000 at 105 MHz";
  i.width = Hd720::kWidth, i.height = Hd720::kHeight;
  i.params = hd720_params;
  i.make = [](const params::ParamSet& p, const RunContext& run) -> std::unique_ptr<Board> {
    if (run.gdb_port >= 0 || !run.trace_bus.empty() || run.any_firmware_test_option())
      throw std::invalid_argument(
          "--gdb, --trace-bus, --console, --console-in, --fail-on-trap, --fail-on-error and --require-verdict are "
          "options of --platform rc100 (hd720 has no firmware)");
    sc_core::sc_report_handler::set_actions("lensvp/hd_source", sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
    sc_core::sc_report_handler::set_actions("lensvp/line_buffer", sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
    return std::make_unique<Hd720>("hd720", hd720_config(p, run));
  };
  return i;
}

BoardView Hd720::view() {
  BoardView v = board_view("hd720", frame_store, sink.display(), fpga_clock, video);
  // Frame-store read cycles (the line-buffer fills) for the pixels shown.
  v.reads = [this] { return frame_store.bank_stats(0).read_cycles + frame_store.bank_stats(1).read_cycles; };
  v.pixels = [this] { return unit.rows_out() * std::uint64_t(kWidth); };
  if (fifo) v.fifo_fill = [this] { return fifo->line_fill(); }, v.output_fifo = fifo.get();
  v.buffer_rows = [this] { return unit.line_buffer_rows(); };
  v.dropped = [this] { return source.frames_dropped(); };
  v.source_track = "720p source (frame-store write port)";
  v.unit_track = "resampling unit (frame-store read port: line-buffer fills)";
  v.display_track = fifo ? "720p sink (through the output FIFO)" : "720p sink";
  if (cfg.mesh_file.empty()) v.exact_lens = hd720_lens(cfg);
  else v.no_reference_note = "no exact mapping with --mesh: nothing to compare against";
  v.grey = cfg.channels == 1;
  return v;
}

void Hd720::report(nlohmann::json& j) const {
  const models::UnitDatapath& dp = unit.datapath();
  const double sim_s = sc_core::sc_time_stamp().to_seconds();
  const double frame_rate = video.frame_rate();
  const double required = unit.required_clock_mhz();
  // What the unit's throughput alone would allow, with a whole frame of output buffering.
  const double frame_buffered_fps =
      unit.max_frame_cycles() ? cfg.clock_mhz * 1e6 / double(unit.max_frame_cycles()) : frame_rate;
  const auto& m = core->mesh();
  nlohmann::json mesh_j = {{"square", m.square}, {"cols", m.cols}, {"rows", m.rows},
                           {"bits", m.memory_bits()}, {"source", cfg.mesh_file.empty() ? "barrel" : cfg.mesh_file}};
  nlohmann::json mesh_error = nullptr;
  if (cfg.mesh_file.empty()) {
    const core::CorrectionConfig lens = hd720_lens(cfg);
    const resampler::MeshError e = resampler::mesh_error(m, resampler::exact_barrel_map(lens, lens.width, lens.height));
    mesh_error = e.worst_px;
    mesh_j["error"] = {{"worst_px", e.worst_px}, {"rms_px", e.rms_px}, {"worst_bilinear_px", e.worst_bilinear_px},
                       {"worst_at", {e.worst_x, e.worst_y}}, {"max_abs_dx", e.max_abs_dx}, {"max_abs_dy", e.max_abs_dy}};
  }
  j["fps"] = cfg.fps;
  j["dac_fps"] = frame_rate;
  j["sustainable_fps"] = sustainable_fps(frame_rate, cfg.clock_mhz, required, sink.underruns(), j["output_fps"].get<double>());
  j["frame_buffered_fps"] = frame_buffered_fps;
  j["input_fps"] = source.frames_written() / sim_s;
  j["input_frames"] = source.frames_written();
  j["dropped_input_frames"] = source.frames_dropped();
  add_input_ahead_stats(j, source.frame_source());
  j["underruns"] = sink.underruns();
  const int total_blocks = bram_blocks_total();
  j["bram_blocks"] = {{"line_buffer", line_buffer.blocks()},
                      {"mesh", mesh_blocks()},
                      {"fir_bank", fir_blocks()},
                      {"output_fifo", fifo_blocks()},
                      {"total", total_blocks},
                      {"device", fpga.blocks},
                      {"fits_device", total_blocks <= fpga.blocks},
                      {"paper_configuration", paper_configuration(fpga)}};
  j["bram_memories"] = memories_json(memories());
  if (fifo) j["bram_memories"]["output_fifo"] = memory_json(1, fifo->depth(), fifo->width_bits(), fifo->footprint());
  j["multipliers"] = multipliers_json(multipliers(), dp.initiation_interval());
  j["fits_device"] = total_blocks <= fpga.blocks && multipliers().fits();
  std::string why;
  if (total_blocks > fpga.blocks)
    why = std::to_string(total_blocks) + " block RAMs needed, the " + fpga.name + " has " + std::to_string(fpga.blocks);
  if (!multipliers().fits()) why += (why.empty() ? "" : "; ") + multipliers().reason();
  j["fits_reason"] = why.empty() ? nlohmann::json(nullptr) : nlohmann::json(why);
  j["channels"] = cfg.channels;
  j["fir"] = {{"taps", core->bank().taps}, {"phases", core->bank().phases}, {"window", resampler::to_string(cfg.window)}};
  j["line_buffer_lines"] = cfg.line_buffer_lines;
  j["lines_needed"] = core->lines_needed();
  j["latency_lines"] = unit.lead_lines();
  j["latency_clocks"] = unit.latency_clocks(video.line_period());
  j["pipeline_latency_clocks"] = dp.latency_clocks();
  j["initiation_interval"] = dp.initiation_interval();
  j["active_mpix_per_s"] = video.active_pixel_rate() / 1e6;
  j["unit_mpix_per_s"] = dp.pixel_rate() / 1e6;
  j["mesh_bits"] = m.memory_bits();
  j["mesh_error_px"] = mesh_error;
  j["mesh"] = mesh_j;
  j["clock_mhz"] = cfg.clock_mhz;
  j["required_clock_mhz"] = required;
  j["pixel_clock_mhz"] = video.pixel_clock.mhz;
  j["output_fifo"] = output_fifo_json(path, fifo.get());
  j["swap"] = models::to_string(cfg.swap);
  j["k"] = cfg.mesh_file.empty() ? nlohmann::json(cfg.k) : nlohmann::json(nullptr);
}

void Hd720::summary(std::ostream& os, const nlohmann::json& j) const {
  const models::UnitDatapath& dp = unit.datapath();
  const auto& m = core->mesh();
  os << std::fixed << std::setprecision(2) << "  unit at " << cfg.clock_mhz << " MHz: " << dp.initiation_interval()
     << " clocks/pixel = " << dp.pixel_rate() / 1e6 << " Mpix/s for " << video.active_pixel_rate() / 1e6
     << " Mpix/s active; " << sustainable_phrase(j) << ", needs "
     << j["required_clock_mhz"].get<double>() << " MHz\n"
     << "  display path: " << display_path_line(path, fifo.get(), video.pixel_clock.mhz) << "\n"
     << "  latency " << unit.lead_lines() << " lines + " << dp.latency_clocks()
     << " pipeline clocks = " << j["latency_clocks"].get<std::uint64_t>() << " clocks; line buffer "
     << cfg.line_buffer_lines << " lines (mesh needs " << core->lines_needed() << ")\n"
     << "  block RAMs: line buffer " << line_buffer.blocks() << ", mesh " << mesh_blocks() << ", FIR " << fir_blocks()
     << ", output FIFO " << (fifo ? fifo_blocks_phrase(*fifo) : "0") << " = " << bram_blocks_total() << " of " << fpga.blocks << " ("
     << fpga.name << ")\n"
     << "  mesh " << m.cols << "x" << m.rows << " squares of " << m.square << " px, " << m.memory_bits() << " bits";
  if (!j["mesh_error_px"].is_null()) os << ", worst error " << std::setprecision(4) << j["mesh_error_px"].get<double>() << " px";
  os << "\n  FIR multipliers: " << multipliers().total() << " of the device's " << fpga.multipliers << " ("
     << (multipliers().fits() ? "fits" : "does NOT fit: " + multipliers().reason()) << ")\n";
}

}  // namespace lensvp::platform
