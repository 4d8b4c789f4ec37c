// lensvp run --platform hd720 [...]: the 720p fine-resampling board, simulated.
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <nlohmann/json.hpp>

#include "cli/calib_options.h"
#include "cli/commands.h"
#include "cli/inside_run.h"
#include "cli/options.h"
#include "cli/run_common.h"
#include "cli/resources_json.h"
#include "cli/run_options.h"
#include "hd720/hd720.h"
#include "line_buffer/line_buffer.h"

namespace lensvp::cli {

namespace {

platform::Hd720Config hd720_config(const RunOptions& o) {
  if (o.firmware || !o.keys.empty() || !o.trace_bus.empty())
    throw UsageError("--firmware, --keys and --trace-bus are options of --platform rc100");
  platform::Hd720Config c;
  c.input = o.input;
  c.input_ahead = o.input_ahead;
  c.frames = o.frames;
  c.fps = o.fps ? o.fps : 50;
  c.mesh_file = o.mesh;
  if (!o.mesh.empty() && (o.k_given || !o.centre.empty()))
    throw UsageError("--mesh describes the lens: give it without --k / --centre");
  if (o.k_given) c.k = o.k;
  if (!o.centre.empty())
    std::tie(c.centre_x, c.centre_y) = parse_centre(o.centre, platform::Hd720::kWidth, platform::Hd720::kHeight);
  c.norm = core::normalisation_from_string(o.norm);
  if (o.clock_given) c.clock_mhz = o.clock_mhz;
  if (o.output_fifo >= 0) c.output_fifo = o.output_fifo;
  c.line_buffer_lines = o.line_buffer;
  c.taps = o.taps;
  c.phases = o.phases;
  c.window = resampler::window_from_string(o.window);
  c.channels = o.channels;
  if (!o.multipliers.empty()) {
    // N (both units) or V,H; each unit needs at least one, and more than its products a pixel
    // (vertical: 2 samples x taps, horizontal: taps) would stand idle.
    int v = 0, h = 0;
    char sep = 0, junk = 0;
    std::istringstream in(o.multipliers);
    const bool pair = o.multipliers.find(',') != std::string::npos;
    bool ok = pair ? bool(in >> v >> sep >> h) && sep == ',' : bool(in >> v);
    if (!pair) h = v;
    ok = ok && !(in >> junk) && v >= 1 && v <= 2 * c.taps && h >= 1 && h <= c.taps;
    if (!ok)
      throw UsageError("--multipliers '" + o.multipliers + "' is not N or V,H with 1 <= V <= " +
                       std::to_string(2 * c.taps) + " (vertical, per channel) and 1 <= H <= " + std::to_string(c.taps) +
                       " (horizontal) for " + std::to_string(c.taps) + " taps");
    c.v_multipliers = v, c.h_multipliers = h;
  }
  c.swap = models::swap_policy_from_string(o.swap);
  c.out_dir = prepare_run_outputs(o);
  return c;
}

// The paper's configuration costed the way this board is.
nlohmann::json paper_configuration(const models::BramDevice& dev) {
  const models::BramBudget p = models::paper_bram_budget(dev);
  return {{"image", "256x1024 grey"}, {"line_buffer", p.line_buffer}, {"mesh", p.mesh}, {"fir_bank", p.fir_bank},
          {"total", p.total()}, {"paper_total", 20}};
}

}  // namespace

int run_hd720(const RunOptions& o) {
  const platform::Hd720Config cfg = hd720_config(o);
  sc_core::sc_report_handler::set_actions("lensvp/hd_source", sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
  sc_core::sc_report_handler::set_actions("lensvp/line_buffer", sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
  InsideRun inside(o.inside);
  std::unique_ptr<platform::Hd720> board;
  try {
    board = std::make_unique<platform::Hd720>("hd720", cfg);
    inside.attach(*board, cfg.mesh_file.empty());
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (write_board_diagram(o, *board, board->clock_domains())) return 0;
  // Temporal decoupling: one 720p line of lead at most.
  tlm::tlm_global_quantum::instance().set(board->video.line_period());
  const double wall = simulate(o, board->unit.on_frame_done);

  const platform::Hd720& b = *board;
  const models::UnitDatapath& dp = b.unit.datapath();
  const double sim_s = sc_core::sc_time_stamp().to_seconds();
  const auto& frames = b.sink.frames();
  const double frame_rate = b.video.frame_rate();
  const double required = b.unit.required_clock_mhz();
  // What the unit's throughput alone would allow, with a whole frame of output buffering.
  const double frame_buffered_fps =
      b.unit.max_frame_cycles() ? cfg.clock_mhz * 1e6 / double(b.unit.max_frame_cycles()) : frame_rate;
  const int lead = b.unit.lead_lines();
  const std::uint64_t latency_clocks = b.unit.latency_clocks(b.video.line_period());

  const auto& mesh = b.core->mesh();
  nlohmann::json mesh_j = {{"square", mesh.square}, {"cols", mesh.cols}, {"rows", mesh.rows},
                           {"bits", mesh.memory_bits()}, {"source", cfg.mesh_file.empty() ? "barrel" : cfg.mesh_file}};
  nlohmann::json mesh_error = nullptr;
  if (cfg.mesh_file.empty()) {
    const core::CorrectionConfig lens = platform::hd720_lens(cfg);
    const resampler::MeshError e =
        resampler::mesh_error(mesh, resampler::exact_barrel_map(lens, lens.width, lens.height));
    mesh_error = e.worst_px;
    mesh_j["error"] = {{"worst_px", e.worst_px}, {"rms_px", e.rms_px}, {"worst_bilinear_px", e.worst_bilinear_px},
                       {"worst_at", {e.worst_x, e.worst_y}}, {"max_abs_dx", e.max_abs_dx}, {"max_abs_dy", e.max_abs_dy}};
  }

  nlohmann::json j;
  j["platform"] = "hd720";
  j["fps"] = cfg.fps;
  const int good = add_frame_stats(j, frames, b.frame_store, b.fpga_clock.cycles_in(sc_core::sc_time_stamp()),
                                   platform::Hd720::kWidth, platform::Hd720::kHeight, wall);
  const int torn = j["torn_frames"].get<int>();
  j["dac_fps"] = frame_rate;
  const double sustainable =
      sustainable_fps(frame_rate, cfg.clock_mhz, required, b.sink.underruns(), j["output_fps"].get<double>());
  j["sustainable_fps"] = sustainable;
  j["frame_buffered_fps"] = frame_buffered_fps;
  j["input_fps"] = b.source.frames_written() / sim_s;
  j["input_frames"] = b.source.frames_written();
  j["dropped_input_frames"] = b.source.frames_dropped();
  add_input_ahead_stats(j, b.source.frame_source());
  j["underruns"] = b.sink.underruns();
  const int total_blocks = b.bram_blocks_total();
  j["bram_blocks"] = {{"line_buffer", b.line_buffer.blocks()},
                      {"mesh", b.mesh_blocks()},
                      {"fir_bank", b.fir_blocks()},
                      {"output_fifo", b.fifo_blocks()},
                      {"total", total_blocks},
                      {"device", b.fpga.blocks},
                      {"fits_device", total_blocks <= b.fpga.blocks},
                      {"paper_configuration", paper_configuration(b.fpga)}};
  j["bram_memories"] = memories_json(b.memories());
  if (b.fifo)
    j["bram_memories"]["output_fifo"] =
        memory_json(1, b.fifo->depth(), b.fifo->width_bits(), b.fifo->footprint());
  j["multipliers"] = multipliers_json(b.multipliers(), dp.initiation_interval());
  j["fits_device"] = total_blocks <= b.fpga.blocks && b.multipliers().fits();
  {
    std::string why;
    if (total_blocks > b.fpga.blocks)
      why = std::to_string(total_blocks) + " block RAMs needed, the " + b.fpga.name + " has " +
            std::to_string(b.fpga.blocks);
    if (!b.multipliers().fits()) why += (why.empty() ? "" : "; ") + b.multipliers().reason();
    j["fits_reason"] = why.empty() ? nlohmann::json(nullptr) : nlohmann::json(why);
  }
  j["channels"] = cfg.channels;
  j["fir"] = {{"taps", b.core->bank().taps}, {"phases", b.core->bank().phases}, {"window", o.window}};
  j["line_buffer_lines"] = cfg.line_buffer_lines;
  j["lines_needed"] = b.core->lines_needed();
  j["latency_lines"] = lead;
  j["latency_clocks"] = latency_clocks;
  j["pipeline_latency_clocks"] = dp.latency_clocks();
  j["initiation_interval"] = dp.initiation_interval();
  j["active_mpix_per_s"] = b.video.active_pixel_rate() / 1e6;
  j["unit_mpix_per_s"] = dp.pixel_rate() / 1e6;
  j["mesh_bits"] = mesh.memory_bits();
  j["mesh_error_px"] = mesh_error;
  j["mesh"] = mesh_j;
  j["clock_mhz"] = cfg.clock_mhz;
  j["required_clock_mhz"] = required;
  j["pixel_clock_mhz"] = b.video.pixel_clock.mhz;
  j["output_fifo"] = output_fifo_json(b.path, b.fifo.get());
  j["swap"] = o.swap;
  j["k"] = cfg.mesh_file.empty() ? nlohmann::json(cfg.k) : nlohmann::json(nullptr);
  if (straightness_wanted(o)) j["straightness"] = frame_straightness_json(b.sink.last_image(), o.board);
  inside.finish(j);

  write_stats(o, j);
  if (!o.quiet) {
    std::cout << std::fixed << std::setprecision(2) << interrupted_line() << "hd720: " << frames.size() << " output frames in "
              << sim_s * 1e3 << " ms simulated (" << wall << " s wall, " << j["sim_frames_per_wall_s"].get<double>()
              << " frames/s, " << j["sim_mpix_per_s"].get<double>() << " Mpix/s)\n"
              << "  input  " << b.source.frames_written() << " frames (" << j["input_fps"].get<double>() << " fps), "
              << b.source.frames_dropped() << " dropped; swap " << o.swap << "\n"
              << "  output " << good << " frames without underrun (" << j["output_fps"].get<double>() << " fps of "
              << frame_rate << "), underruns " << b.sink.underruns() << ", torn " << torn << "\n"
              << "  unit at " << cfg.clock_mhz << " MHz: " << dp.initiation_interval() << " clocks/pixel = "
              << dp.pixel_rate() / 1e6 << " Mpix/s for " << b.video.active_pixel_rate() / 1e6
              << " Mpix/s active; sustainable " << sustainable << " fps, needs " << required << " MHz\n"
              << "  display path: " << display_path_line(b.path, b.fifo.get(), b.video.pixel_clock.mhz) << "\n"
              << "  latency " << lead << " lines + " << dp.latency_clocks() << " pipeline clocks = " << latency_clocks
              << " clocks; line buffer " << cfg.line_buffer_lines << " lines (mesh needs " << b.core->lines_needed()
              << ")\n"
 << "  block RAMs: line buffer " << b.line_buffer.blocks() << ", mesh " << b.mesh_blocks() << ", FIR "
              << b.fir_blocks() << ", output FIFO " << b.fifo_blocks() << " = " << total_blocks << " of " << b.fpga.blocks << " (" << b.fpga.name << ")\n"
              << "  mesh " << mesh.cols << "x" << mesh.rows << " squares of " << mesh.square << " px, "
              << mesh.memory_bits() << " bits";
    if (!mesh_error.is_null()) std::cout << ", worst error " << std::setprecision(4) << mesh_error.get<double>() << " px";
    std::cout << "\n  FIR multipliers: " << b.multipliers().total() << " of the device's " << b.fpga.multipliers << " ("
              << (b.multipliers().fits() ? "fits" : "does NOT fit: " + b.multipliers().reason()) << ")";
    std::cout << "\n" << straightness_line(j.value("straightness", nlohmann::json()), "the last frame");
  }
  return run_interrupted() ? 128 + run_interrupted() : 0;
}

}  // namespace lensvp::cli
