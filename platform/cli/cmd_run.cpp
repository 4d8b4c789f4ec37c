// lensvp run --platform rc100 [...]: the whole board, simulated.
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <sstream>
#include <sys/stat.h>

#include "cli/calib_options.h"
#include "cli/checked_options.h"
#include "cli/commands.h"
#include "cli/inside_run.h"
#include "cli/resources_json.h"
#include "cli/options.h"
#include "cli/run_common.h"
#include "cli/run_options.h"
#include "cli/stats_json.h"
#include "hd720/hd720.h"
#include "rc100/rc100.h"

namespace lensvp::cli {

namespace {

#ifndef LENSVP_DEFAULT_FW_ELF
#define LENSVP_DEFAULT_FW_ELF ""
#endif

// --firmware without a file: the rv32 image this build made.
std::string default_firmware_image() {
  const std::string path = LENSVP_DEFAULT_FW_ELF;
  struct stat st {};
  if (path.empty() || ::stat(path.c_str(), &st) != 0)
    throw UsageError("--firmware: no firmware image at '" + path +
                     "' (the build makes build/sw/lensvp_fw_rv32.elf when riscv64-unknown-elf-gcc is installed); "
                     "give --firmware FILE.elf or --firmware host");
  return path;
}

int run_rc100(const RunOptions& o) {
  platform::Rc100Config cfg;
  cfg.input = o.input;
  cfg.input_ahead = o.input_ahead;
  cfg.frames = o.frames;
  cfg.correction.k = o.k;
  cfg.correction.norm = core::normalisation_from_string(o.norm);
  if (!o.centre.empty())
    std::tie(cfg.correction.centre_x, cfg.correction.centre_y) =
        parse_centre(o.centre, platform::Rc100::kWidth, platform::Rc100::kHeight);
  cfg.correction.width = platform::Rc100::kWidth;
  cfg.correction.height = platform::Rc100::kHeight;
  core::make_pipeline_params(cfg.correction);  // refuse a bad k before building anything
  cfg.interp = core::interp_variant_from_string(o.interp);
  cfg.swap = models::swap_policy_from_string(o.swap);
  cfg.clock_mhz = o.clock_mhz;
  cfg.output_fifo = o.output_fifo < 0 ? 0 : o.output_fifo;
  if ((!o.keys.empty() || !o.trace_bus.empty()) && !o.firmware)
    throw UsageError("--keys and --trace-bus need --firmware (the CPU model runs the firmware)");
  cfg.firmware = o.firmware;
  if (o.firmware && o.firmware_image != "host")
    cfg.firmware_image = o.firmware_image.empty() ? default_firmware_image() : o.firmware_image;
  if (o.gdb >= 0 && cfg.firmware_image.empty())
    throw UsageError("--gdb debugs the rv32 image: give it with --firmware [FILE.elf] (not --firmware host)");
  cfg.fw_boot_block = o.fw_config_given;
  if (o.gdb >= 0 && !o.diagram.empty())
    throw UsageError("--gdb and --diagram: --diagram draws the board without simulating, there is nothing to debug");
  cfg.gdb_port = o.gdb;
  cfg.cpu_mhz = o.cpu_mhz;
  cfg.k_step = o.k_step;
  cfg.trace_bus = o.trace_bus;
  if (!o.keys.empty()) {
    try {
      cfg.keys = platform::read_key_script(o.keys);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  }
  cfg.out_dir = prepare_run_outputs(o);
  InsideRun inside(o.inside);

  sc_core::sc_report_handler::set_actions("lensvp/video_decoder", sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
  std::unique_ptr<platform::Rc100> board;
  try {
    board = std::make_unique<platform::Rc100>("rc100", cfg);
    inside.attach(*board);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (write_board_diagram(o, *board, board->clock_domains())) return 0;
  // Temporal decoupling: one VGA line of lead at most.
  tlm::tlm_global_quantum::instance().set(board->vga.line_period());
  const double wall = simulate(o, board->pipeline.on_frame_done);
  try {
    board->finish_trace();
  } catch (const std::runtime_error& e) {
    throw UsageError(std::string("--trace-bus: ") + e.what());
  }

  const platform::Rc100& b = *board;
  const double sim_s = sc_core::sc_time_stamp().to_seconds();
  const auto& frames = b.dac.frames();
  const core::InterpCounters n = b.interp.counters();
  const double frame_rate = b.vga.frame_rate();
  const double required = b.interp.required_clock_mhz();

  nlohmann::json j;
  j["platform"] = "rc100";
  const int good = add_frame_stats(j, frames, b.frame_store, b.core_clock.cycles_in(sc_core::sc_time_stamp()),
                                   platform::Rc100::kWidth, platform::Rc100::kHeight, wall);
  const int torn = j["torn_frames"].get<int>();
  j["dac_fps"] = frame_rate;
  const double sustainable =
      sustainable_fps(frame_rate, o.clock_mhz, required, b.dac.underruns(), j["output_fps"].get<double>());
  j["sustainable_fps"] = sustainable;
  j["input_fps"] = b.decoder.frames_written() / sim_s;
  j["input_frames"] = b.decoder.frames_written();
  j["dropped_input_frames"] = b.decoder.frames_dropped();
  add_input_ahead_stats(j, b.decoder.source());
  j["underruns"] = b.dac.underruns();
  j["framestore_reads_per_pixel"] = n.framestore_reads_per_pixel();
  j["interpolator"] = interp_counters_json(n);
  j["three_point_pixels"] = n.three_point_pixels;
  const int fifo_blocks = b.fifo ? b.fifo->bram_blocks() : 0;
  const int total_blocks = b.lut_ram.blocks() + b.interp.bram_blocks() + fifo_blocks;
  j["bram_blocks"] = {{"correction", b.lut_ram.blocks()},
                      {"interpolation", b.interp.bram_blocks()},
                      {"output_fifo", fifo_blocks},
                      {"total", total_blocks},
                      // with the paper's decoder/VGA (4) and keyboard (1) blocks beside them
                      {"fits_device", total_blocks + 5 <= b.fpga.blocks},
                      {"device", b.fpga.blocks},
                      {"paper_table1", {{"correction", 1}, {"interpolation", 3}, {"video_decoder_vga", 4}, {"keyboard", 1}, {"total", 9}}}};
  {
    nlohmann::json mem = nlohmann::json::object();
    mem["magnification_lut"] = memory_json(1, b.lut_ram.depth(), b.lut_ram.width(), b.lut_ram.footprint());
    const auto& rams = b.interp.cache_rams();
    if (!rams.empty())
      mem["row_cache"] = memory_json(int(rams.size()), rams[0]->depth(), rams[0]->width(), rams[0]->footprint());
    if (b.fifo) mem["output_fifo"] = memory_json(1, b.fifo->depth(), b.fifo->width_bits(), b.fifo->footprint());
    j["bram_memories"] = mem;
  }
  // Spartan-II has no hard multipliers: the paper reports its arithmetic as logic (CLBs).
  j["multipliers"] = {{"device", b.fpga.multipliers},
                      {"total", 0},
                      {"fits_device", true},
                      {"note", "Spartan-II has no hard multipliers: the correction's and the interpolator's "
                               "multipliers are CLB logic (2003 Table 1)"},
                      {"paper_clbs", {{"correction", 270}, {"interpolation", 329}, {"video_decoder_vga", 235},
                                      {"keyboard", 129}, {"total", 971}, {"device", 1172}}}};
  j["fits_device"] = j["bram_blocks"]["fits_device"].get<bool>();
  j["fits_reason"] = j["fits_device"].get<bool>()
                         ? nlohmann::json(nullptr)
                         : nlohmann::json(std::to_string(total_blocks + 5) + " block RAMs needed (with the decoder/VGA "
                                          "and keyboard's 5), the " + b.fpga.name + " has " +
                                          std::to_string(b.fpga.blocks));
  j["latency_clocks"] = models::DistortionUnit::kLatencyClocks + models::InterpolationUnit::kLatencyClocks;
  j["clock_mhz"] = o.clock_mhz;
  j["pixel_clock_mhz"] = b.vga.pixel_clock.mhz;
  j["required_clock_mhz"] = required;
  j["output_fifo"] = output_fifo_json(b.path, b.fifo.get());
  j["interp"] = o.interp;
  j["swap"] = o.swap;
  j["k"] = o.k;  // at boot
  j["k_end"] = b.regs.peek(LENSVP_REG_K) / 65536.0;  // in the K register at the end (keys step it)
  if (straightness_wanted(o)) j["straightness"] = frame_straightness_json(b.dac.last_image(), o.board);
  inside.finish(j);
  const platform::FirmwareReport fw = b.firmware_report();
  if (b.has_firmware()) {
    j["firmware"] = {{"boot_us", fw.boot_done.to_seconds() * 1e6},
                     {"bus_accesses", fw.bus_accesses},
                     {"interrupts", fw.interrupts},
                     {"vsyncs", fw.state.vsyncs},
                     {"input_frames", fw.state.in_frames},
                     {"keys", fw.state.keys},
                     {"k_refused", fw.state.k_refused},
                     {"k_final", fw.state.k_q16 / 65536.0},
                     {"fw_status", b.regs.peek(LENSVP_REG_FW_STATUS)},
                     {"status", b.regs.peek(LENSVP_REG_STATUS)},
                     {"mode", b.rv32 ? "image" : "host"}};
  }
  if (b.rv32) {
    const models::Rv32Cpu& cpu = *b.rv32;
    const std::uint64_t total = cpu.clock().cycles_in(sc_core::sc_time_stamp());
    auto& f = j["firmware"];
    f["image"] = b.image->path;
    f["cpu_mhz"] = o.cpu_mhz;
    f["instructions"] = cpu.instructions();
    f["cycles"] = cpu.busy_cycles();
    f["cpu_load"] = total ? double(cpu.busy_cycles()) / double(total) : 0.0;
    f["irq_latency_ns"] = {{"worst", cpu.worst_latency().to_seconds() * 1e9},
                           {"mean", cpu.mean_latency().to_seconds() * 1e9},
                           {"samples", cpu.latency_samples()}};
  }

  write_stats(o, j);
  if (!o.quiet) {
    std::cout << std::fixed << std::setprecision(2) << interrupted_line() << "rc100: " << frames.size() << " output frames in " << sim_s * 1e3
              << " ms simulated (" << wall << " s wall, " << j["sim_frames_per_wall_s"].get<double>() << " frames/s, "
              << j["sim_mpix_per_s"].get<double>() << " Mpix/s)\n"
              << "  input  " << b.decoder.frames_written() << " frames (" << j["input_fps"].get<double>() << " fps), "
              << b.decoder.frames_dropped() << " dropped; swap " << o.swap << "\n"
              << "  output " << good << " frames without underrun (" << j["output_fps"].get<double>() << " fps of "
              << frame_rate << "), underruns " << b.dac.underruns() << ", torn " << torn << "\n"
              << "  interpolator " << o.interp << ": " << std::setprecision(3) << n.framestore_reads_per_pixel()
              << " frame-store reads/pixel, three-point " << n.three_point_pixels << "; sustainable "
              << std::setprecision(2) << sustainable << " fps, needs " << required << " MHz (runs at "
              << o.clock_mhz << ")\n"
              << "  display path: " << display_path_line(b.path, b.fifo.get(), b.vga.pixel_clock.mhz) << "\n"
              << "  block RAMs: correction " << b.lut_ram.blocks() << ", interpolation " << b.interp.bram_blocks()
              << (b.fifo ? ", output FIFO " + std::to_string(fifo_blocks) : std::string()) << " of " << b.fpga.blocks
              << " (paper: 1 and 3)\n"
              << straightness_line(j.value("straightness", nlohmann::json()), "the last frame");
    if (b.has_firmware())
      std::cout << "  firmware: booted in "
                << std::setprecision(1) << fw.boot_done.to_seconds() * 1e6 << " us (" << fw.bus_accesses
                << " bus accesses in all), " << fw.interrupts << " interrupts, " << fw.state.keys << " keys, "
                << fw.state.k_refused << " k refused, k now " << std::setprecision(4) << fw.state.k_q16 / 65536.0
                << "\n";
    if (b.rv32) {
      const auto& f = j["firmware"];
      std::cout << "  rv32 core (" << b.image->path << "): " << f["instructions"].get<std::uint64_t>() << " instructions, "
                << f["cycles"].get<std::uint64_t>() << " cycles at " << std::setprecision(2) << o.cpu_mhz
                << " MHz, load " << std::setprecision(3) << 100.0 * f["cpu_load"].get<double>()
                << " %, interrupt latency worst " << std::setprecision(0)
                << f["irq_latency_ns"]["worst"].get<double>() << " ns, mean "
                << f["irq_latency_ns"]["mean"].get<double>() << " ns\n";
    }
  }
  return run_interrupted() ? 128 + run_interrupted() : 0;
}

}  // namespace

Runner add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("run", "simulate a whole platform");
  auto o = std::make_shared<RunOptions>();
  cmd->add_option("--platform", o->platform, "board to simulate: rc100 | hd720")
      ->check(one_of({"rc100", "hd720"}))->capture_default_str();
  cmd->add_option("--input", o->input, "image or video file (default: built-in test pattern)");
  o->input_ahead = models::kDefaultInputAhead;
  cmd->add_option("--input-ahead", o->input_ahead,
                  "video input: frames decoded and fitted ahead on a worker thread, handed over in order (0: decode "
                  "in the simulation thread; the frames are the same)")
      ->check(range(0, 64))->capture_default_str();
  cmd->add_option("--frames", o->frames, "output frames to simulate")->check(range(1, 1000000))->capture_default_str();
  cmd->add_option("--k", o->k, "normalised distortion parameter k (hd720: the resampler core's default lens)")->capture_default_str();
  cmd->add_option("--centre", o->centre, "centre of distortion X,Y in pixels (default: image centre)");
  cmd->add_option("--norm", o->norm, "where r_u^2 = 1: corner | edge")->check(one_of({"corner", "edge"}))->capture_default_str();
  cmd->add_option("--interp", o->interp, "interpolator: four | cache1 | cache2")
      ->check(one_of({"four", "cache1", "cache2"}))->capture_default_str();
  cmd->add_option("--clock-mhz", o->clock_mhz, "FPGA core clock (SRAM, pipeline, interpolator) in MHz (hd720: 105)")
      ->check(range(1.0, 1000.0))->capture_default_str();
  cmd->add_option("--output-fifo", o->output_fifo,
                  "pixels of FIFO between the correction unit and the display, crossing from the core clock to the "
                  "pixel clock (rc100 default 0: none, lock-step; hd720 default 512)")
      ->check(range(0, models::kMaxOutputFifo));
  cmd->add_option("--swap", o->swap, "bank swap policy: immediate | vsync")
      ->check(one_of({"immediate", "vsync"}))->capture_default_str();
  cmd->add_option("--out", o->out, "directory for the displayed frames (PNG)");
  cmd->add_option("--stats", o->stats, "write the figures as one JSON object to this file");
  auto* firmware = cmd->add_option("--firmware", o->firmware_image,
                                   "boot with the firmware (sw/) instead of the boot master: the rv32 image on the RV32 "
                                   "core (default: the one the build made, or FILE.elf), or 'host' (host-compiled)")
                       ->expected(0, 1);
  cmd->add_option("--gdb", o->gdb, "rv32 image: GDB stub on 127.0.0.1:PORT (0: any free port); waits for gdb-multiarch")
      ->check(range(0, 65535));
  cmd->add_option("--cpu-mhz", o->cpu_mhz, "rv32 image: the RV32 core's clock in MHz")->check(range(1.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--keys", o->keys, "keyboard script: 'time_ms key' lines, keys + and - step k (with --firmware)");
  cmd->add_option("--k-step", o->k_step, "k change per key press (with --firmware)")->check(range(0.0, 1.0))->capture_default_str();
  cmd->add_option("--trace-bus", o->trace_bus, "log the firmware's bus accesses with simulated times to FILE ('-': stderr)");
  cmd->add_option("--config", o->config, "k, centre and norm from a lensvp calibrate file (--k/--centre/--norm override it)");
  cmd->add_option("--board", o->board, "chessboard (inner corners) whose straightness the last frame is measured for")
      ->capture_default_str();
  auto* fps = cmd->add_option("--fps", o->fps, "hd720: source and sink frame rate, 50 | 60 (default 50)")
                  ->check(one_of({"50", "60"}));
  auto* mesh = cmd->add_option("--mesh", o->mesh, "hd720: displacement mesh file instead of the barrel model");
  auto* lines = cmd->add_option("--line-buffer", o->line_buffer, "hd720: line-buffer depth, lines")
                    ->check(range(1, 1024))->capture_default_str();
  auto* taps = cmd->add_option("--taps", o->taps, "hd720: FIR taps (both units)")->check(range(2, 16))
                   ->capture_default_str();
  auto* phases = cmd->add_option("--phases", o->phases, "hd720: FIR sub-pixel phases")->check(range(2, 256))
                     ->capture_default_str();
  auto* mults = cmd->add_option("--multipliers", o->multipliers,
                                "hd720: FIR multipliers per channel, N (both units) or V,H (default: one a tap; fewer "
                                "take more clocks a pixel)");
  auto* channels = cmd->add_option("--channels", o->channels, "hd720: the unit's channels, 3 (RGB) or 1 (grey)")
                      ->check(one_of({"1", "3"}))->capture_default_str();
  auto* window = cmd->add_option("--window", o->window, "hd720: FIR window: lanczos | hann | blackman")
                     ->check(one_of({"lanczos", "hann", "blackman"}))->capture_default_str();
  cmd->add_option("--diagram", o->diagram,
                  "write the board as elaborated (modules, socket bindings, address map, clocks, interrupt lines) "
                  "to FILE.dot or FILE.svg (Graphviz), then stop without simulating");
  add_inside_run_options(*cmd, o->inside);
  cmd->add_flag("--force", o->force,
                "overwrite existing --stats / --out / --diagram / --series / --frame-series / --timeline / --vcd files");
  cmd->add_flag("--quiet", o->quiet, "no summary, no progress bar (and no model warnings unless --max-warnings)");
  cmd->add_option("--max-warnings", o->max_warnings, "print at most N model warnings such as underruns (default 10; 0 with --quiet)")
      ->check(range(0, 1000000));
  auto* k = cmd->get_option("--k");
  auto* clock = cmd->get_option("--clock-mhz");
  return [o, cmd, k, clock, fps, mesh, lines, taps, phases, window, firmware, mults, channels] {
    o->firmware = firmware->count() > 0;
    for (const char* lens : {"--k", "--centre", "--norm", "--config", "--interp", "--swap", "--k-step"})
      if (cmd->get_option(lens)->count()) o->fw_config_given = true;
    board_option(o->board);
    check_run_outputs(*o, *cmd);
    limit_warnings(*o);
    // One simulation a process: OpenCV's worker threads (the last frame's chessboard search)
    // cost more CPU spinning than they save (measured: 190 -> 120 ms CPU for 10 rc100 frames).
    cv::setNumThreads(1);
    // Both boards stop themselves after --frames; the kernel's "stopped by user" says nothing.
    sc_core::sc_report_handler::set_actions("/OSCI/SystemC", sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
    const bool hd720 = o->platform == "hd720";
    o->k_given = k->count() > 0;
    o->clock_given = clock->count() > 0;
    if (!o->config.empty()) {
      if (hd720 && mesh->count()) throw UsageError("--config and --mesh both describe the lens: give one of them");
      check_config_size(apply_config_file(o->config, *cmd, o->k, o->centre, o->norm), o->config,
                        hd720 ? platform::Hd720::kWidth : platform::Rc100::kWidth,
                        hd720 ? platform::Hd720::kHeight : platform::Rc100::kHeight);
      o->k_given = true;
    }
    if (hd720) {
      for (const char* rc100_only : {"--interp", "--k-step", "--gdb", "--cpu-mhz"})
        if (cmd->get_option(rc100_only)->count())
          throw UsageError(std::string(rc100_only) + " is an option of --platform rc100");
      if (mesh->count() && cmd->get_option("--norm")->count())
        throw UsageError("--mesh describes the lens: give it without --norm");
      return run_hd720(*o);
    }
    if (fps->count() || mesh->count() || lines->count() || taps->count() || phases->count() || window->count() ||
        mults->count() || channels->count())
      throw UsageError("--fps, --mesh, --line-buffer, --taps, --phases, --window, --multipliers and --channels are "
                       "options of --platform hd720");
    return run_rc100(*o);
  };
}

}  // namespace lensvp::cli
