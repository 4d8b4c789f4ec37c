// The RC100 board as `lensvp run` sees it: its parameters, its configuration from them, its
// probes for the views inside a run, its --stats and summary (with the 2003 paper's Table 1
// figures, which belong to this board).
#include <iomanip>
#include <sstream>

#include "board/board_params.h"
#include "common/hex.h"
#include "board/report.h"
#include "board/resources_json.h"
#include "interp_cache/interp_counters_json.h"
#include "lensvp_regs.h"
#include "rc100/rc100.h"

namespace lensvp::platform {

namespace {

// The paper's Table 1 (Gribbon, Johnston & Bailey 2003) on the XC2S200: block RAMs and CLBs by
// function.  The decoder/VGA's 4 blocks and the keyboard's 1 are not modelled as memories; they
// stand beside the modelled ones when the board is costed against the device.
constexpr int kPaperDecoderVgaBlocks = 4, kPaperKeyboardBlocks = 1;
nlohmann::json paper_table1_blocks() {
  return {{"correction", 1}, {"interpolation", 3}, {"video_decoder_vga", kPaperDecoderVgaBlocks},
          {"keyboard", kPaperKeyboardBlocks}, {"total", 9}};
}
// Whether the modelled block RAMs are the paper's Table 1, memory by memory, and where not,
// why (from the paper's own text).  The decoder/VGA and keyboard blocks are the paper's figures
// (not modelled), so they always agree.
nlohmann::json paper_table1_check(int correction, int interpolation, int fifo, const models::InterpolationUnit& interp,
                                  const models::BramDevice& fpga) {
  nlohmann::json c = nlohmann::json::object();
  const auto row = [&](const char* name, int model, int paper) {
    c[name] = {{"model", model}, {"paper", paper}, {"same", model == paper}};
  };
  row("correction", correction, 1);
  row("interpolation", interpolation, 3);
  row("video_decoder_vga", kPaperDecoderVgaBlocks, kPaperDecoderVgaBlocks);
  row("keyboard", kPaperKeyboardBlocks, kPaperKeyboardBlocks);
  const int total = correction + interpolation + fifo + kPaperDecoderVgaBlocks + kPaperKeyboardBlocks;
  row("total", total, 9);
  if (correction != 1) {  // (a device whose blocks are not the Spartan-II's 4 Kbit)
    c["correction"]["why"] = "the magnification LUT is 256 entries (one block, 'Each Block RAM can provide 256 look-up "
                             "entries', 2003 s3.3)";
    c["correction"]["brief"] = "256 x 16 bits";
  }
  if (interpolation != 3 && !interp.cache_rams().empty()) {
    // The paper's row buffer: 'length equal to the number of horizontal pixels', holding 'a row
    // offset and pixel value' (2003 s3.4.2) in 3 blocks: the widest entry 3 blocks hold that deep.
    const auto& ram = *interp.cache_rams()[0];
    int widest = 0;
    for (const auto& a : fpga.aspects)
      if (a.depth >= ram.depth()) widest = std::max(widest, 3 * a.width);
    std::ostringstream why;
    why << "the row cache is " << interp.cache_rams().size() << " x " << ram.depth() << " entries of " << ram.width()
        << " bits (" << interp.channels() << " x 8-bit samples, with the row tag): " << interpolation
        << " blocks; the paper's buffer (one entry a horizontal pixel: 'a row offset and pixel value', s3.4.2) in 3 "
        << "blocks holds at most " << widest << " bits an entry at that depth, i.e. a grey pixel "
        << "(--channels 1 with cache1 reproduces it)";
    c["interpolation"]["why"] = why.str();
    c["interpolation"]["brief"] = std::to_string(ram.width()) + "-bit entries; 3 blocks hold <= " +
                                  std::to_string(widest) + " bits at " + std::to_string(ram.depth()) +
                                  " deep, a grey pixel: --channels 1";
  } else if (interpolation != 3) {
    c["interpolation"]["why"] = "four reads a pixel keeps no row buffer (the paper's 3 blocks are its row cache, s3.4.2)";
    c["interpolation"]["brief"] = "no row cache";
  }
  if (fifo) {
    c["total"]["why"] = "the output FIFO's blocks are not in the paper (it has none: lock-step with the VGA scan)";
    c["total"]["brief"] = "+" + std::to_string(fifo) + " for the output FIFO, which the paper has not";
  }
  bool same = true;
  for (const char* m : {"correction", "interpolation", "video_decoder_vga", "keyboard", "total"})
    same = same && c[m]["same"].get<bool>();
  c["reproduced"] = same;
  return c;
}

nlohmann::json paper_table1_clbs() {
  return {{"correction", 270}, {"interpolation", 329}, {"video_decoder_vga", 235},
          {"keyboard", 129}, {"total", 971}, {"device", 1172}};
}

// The lens, interpolator and swap are the boot's configuration: any of them given means the
// rv32 image boots with this run's (written into its boot block), not its own.
const char* const kBootConfigParams[] = {"lens.k", "lens.centre", "lens.norm", "interp.variant", "frame_store.swap",
                                         "firmware.k_step"};

void resolve_rc100(params::ParamSet& p) {
  if (p.given("firmware.boot_config")) return;
  for (const char* name : kBootConfigParams)
    if (p.given(name)) return p.set("firmware.boot_config", "true", "(a lens parameter was given)");
}

}  // namespace

params::ParamTree rc100_params() {
  params::ParamTree t;
  declare_run_params(t, 25.175,
                     "FPGA core clock (SRAM banks, pipeline, interpolator); lock-step it is N x the 25.175 MHz pixel "
                     "clock");
  models::FrameSource::declare_params(t, "input");
  t.alias("input.file", "--input");
  t.alias("input.ahead", "--input-ahead");
  declare_lens_params(t, 0.3, Rc100::kWidth, Rc100::kHeight);
  models::InterpolationUnit::declare_params(t, "interp");
  t.alias("interp.variant", "--interp");
  params::Param& channels = t.integer("video.channels", 1, 3, 3, "",
                                      "samples a pixel, decoder to DAC: 3 (BGR) or 1 (grey: the decoder's luma)");
  channels.choices = {"1", "3"};
  t.alias("video.channels", "--channels");
  models::FrameStore::declare_params(t, "frame_store");
  t.alias("frame_store.swap", "--swap");
  models::FrameStore::declare_memory_params(t, "frame_store");
  models::OutputFifo::declare_params(t, "output_fifo", 0);
  t.alias("output_fifo.depth", "--output-fifo");
  // Firmware: none (the boot master pokes the registers), the rv32 image on the RV32 core, or
  // the C firmware compiled for the host (--firmware [FILE.elf | host]).
  t.choice("firmware.mode", {"none", "image", "host"}, "none",
           "boot: none (the boot master), image (the rv32 ELF on the RV32 core) or host (the host-compiled firmware)");
  t.text("firmware.image", "", "the rv32 ELF image (\"\": the one the build made)").is_path = true;
  t.flag("firmware.boot_config", false,
         "image: boot with this run's lens, interpolator and swap (set when any of them is given), else the image's own");
  t.real("firmware.k_step", 0.0, 1.0, 0.05, "", "k change per key press");
  t.alias("firmware.k_step", "--k-step");
  models::Rv32Cpu::declare_params(t, "cpu");
  t.alias("cpu.mhz", "--cpu-mhz");
  Keyboard::declare_params(t, "keyboard");
  t.alias("keyboard.script", "--keys");
  return t;
}

Rc100Config rc100_config(const params::ParamSet& p, const RunContext& run) {
  Rc100Config c;
  c.input = p.text("input.file");
  c.input_ahead = int(p.integer("input.ahead"));
  c.frames = int(p.integer("run.frames"));
  c.channels = int(p.integer("video.channels"));
  c.correction = lens_from_params(p, Rc100::kWidth, Rc100::kHeight);
  core::make_pipeline_params(c.correction);  // refuse a bad k before building anything
  c.interp = core::interp_variant_from_string(p.text("interp.variant"));
  c.swap = models::swap_policy_from_string(p.text("frame_store.swap"));
  c.frame_dram = models::FrameStore::memory_from_params(p, "frame_store");
  c.clock_mhz = p.real("clock.core_mhz");
  c.output_fifo = int(p.integer("output_fifo.depth"));
  const std::string& mode = p.text("firmware.mode");
  c.firmware = mode != "none";
  if ((!p.text("keyboard.script").empty() || !run.trace_bus.empty()) && !c.firmware)
    throw std::invalid_argument("--keys and --trace-bus need --firmware (the CPU model runs the firmware)");
  // (given a value of their own: a board file or stats that repeat the defaults are fine)
  for (const char* firmware_only : {"firmware.k_step", "cpu.mhz"})
    if (p.given(firmware_only) && !c.firmware &&
        p.real(firmware_only) != std::stod(p.tree().at(firmware_only).fallback))
      throw std::invalid_argument(std::string(firmware_only) + " (" +
                                  (std::string(firmware_only) == "cpu.mhz" ? "--cpu-mhz" : "--k-step") +
                                  ") needs --firmware: without it no CPU runs and no key steps k");
  if (mode == "image") {
    c.firmware_image = p.text("firmware.image");
    if (c.firmware_image.empty())
      throw std::invalid_argument("firmware.image: firmware.mode 'image' needs an rv32 ELF image (--firmware FILE.elf)");
  }
  if (run.gdb_port >= 0 && c.firmware_image.empty())
    throw std::invalid_argument("--gdb debugs the rv32 image: give it with --firmware [FILE.elf] (not --firmware host)");
  c.fw_boot_block = p.flag("firmware.boot_config");
  c.gdb_port = run.gdb_port;
  c.cpu_mhz = p.real("cpu.mhz");
  c.memory_protection = p.flag("cpu.memory_protection");
  c.k_step = p.real("firmware.k_step");
  c.trace_bus = run.trace_bus;
  // Firmware tests: the console and the test finisher are the rv32 image's devices.
  const char* image_only = !run.console.empty()      ? "--console"
                           : !run.console_in.empty() ? "--console-in"
                           : !run.fail_on_trap.empty() ? "--fail-on-trap"
                           : run.require_verdict     ? "--require-verdict"
                           : run.fail_on_hang_ms > 0 ? "--fail-on-hang"
                                                     : nullptr;
  if (image_only && c.firmware_image.empty())
    throw std::invalid_argument(std::string(image_only) +
                                " needs the rv32 image (--firmware [FILE.elf]): the console, the test finisher and the "
                                "traps are the RV32 core's (not --firmware host, not without firmware)");
  c.console = run.console;
  c.console_in = run.console_in;
  c.fail_on_trap = run.fail_on_trap == "any"         ? models::Rv32Cpu::TrapStop::any
                   : run.fail_on_trap == "unhandled" ? models::Rv32Cpu::TrapStop::unhandled
                                                     : models::Rv32Cpu::TrapStop::off;
  c.fail_on_error = run.fail_on_error;
  c.require_verdict = run.require_verdict;
  c.fail_on_hang_ms = run.fail_on_hang_ms;
  if (!p.text("keyboard.script").empty()) c.keys = read_key_script(p.text("keyboard.script"));
  c.out_dir = run.out_dir;
  return c;
}

BoardInfo rc100_board_info() {
  BoardInfo i;
  i.name = "rc100";
  i.description = "RC100 (Gribbon, Johnston & Bailey 2003): PAL in, VGA 640x480@60 out, Spartan-II XC2S200";
  i.width = Rc100::kWidth, i.height = Rc100::kHeight;
  i.params = rc100_params;
  i.resolve = resolve_rc100;
  i.make = [](const params::ParamSet& p, const RunContext& run) -> std::unique_ptr<Board> {
    sc_core::sc_report_handler::set_actions("lensvp/video_decoder", sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
    return std::make_unique<Rc100>("rc100", rc100_config(p, run));
  };
  return i;
}

BoardView Rc100::view() {
  BoardView v = board_view("rc100", frame_store, dac.display(), core_clock, vga);
  v.three_point = [this] { return interp.counters().three_point_pixels; };
  v.reads = [this] { return interp.counters().framestore_reads; };
  v.pixels = [this] { return interp.counters().output_pixels; };
  if (fifo) v.fifo_fill = [this] { return fifo->line_fill(); }, v.output_fifo = fifo.get();
  v.dropped = [this] { return decoder.frames_dropped(); };
  v.irq_status = [this] { return std::int64_t(regs.peek(LENSVP_REG_IRQ_STATUS)); };
  v.irq_pending = [this] { return regs.irq_pending(); };
  v.source_track = "PAL decoder (frame-store write port)";
  v.unit_track = "interpolation unit (frame-store read port)";
  v.display_track = fifo ? "VGA DAC (through the output FIFO)" : "VGA DAC";
  core::CorrectionConfig lens = cfg.correction;
  lens.width = kWidth, lens.height = kHeight;
  v.exact_lens = lens;
  v.k_latched = &k_latched_;
  v.grey = cfg.channels == 1;
  if (has_firmware()) {
    CpuProbes c;
    c.track = rv32 ? "firmware CPU (RV32 core)" : "firmware CPU (host-compiled)";
    c.access = &cpu_access_;
    c.state = &cpu_state_;
    c.irq = &irq;
    if (rv32) {
      c.core = &rv32->core();
      c.image = image.get();
      c.cpu_clock = rv32->clock();
      c.ram_base = kCodeRamBase, c.ram_size = kCodeRamSize;
    }
    v.cpu = c;
  }
  return v;
}

void Rc100::report(nlohmann::json& j) const {
  const double sim_s = sc_core::sc_time_stamp().to_seconds();
  const core::InterpCounters n = interp.counters();
  const double frame_rate = vga.frame_rate();
  const double required = interp.required_clock_mhz();
  j["dac_fps"] = frame_rate;
  j["sustainable_fps"] = sustainable_fps(frame_rate, cfg.clock_mhz, required, dac.underruns(), j["output_fps"].get<double>());
  j["input_fps"] = decoder.frames_written() / sim_s;
  j["input_frames"] = decoder.frames_written();
  j["dropped_input_frames"] = decoder.frames_dropped();
  add_input_ahead_stats(j, decoder.source());
  j["underruns"] = dac.underruns();
  j["framestore_reads_per_pixel"] = n.framestore_reads_per_pixel();
  j["interpolator"] = models::interp_counters_json(n);
  j["three_point_pixels"] = n.three_point_pixels;
  const int fifo_blocks = fifo ? fifo->bram_blocks() : 0;
  const int total_blocks = lut_ram.blocks() + interp.bram_blocks() + fifo_blocks;
  const int fixed_blocks = kPaperDecoderVgaBlocks + kPaperKeyboardBlocks;
  const bool fits = total_blocks + fixed_blocks <= fpga.blocks;
  j["bram_blocks"] = {{"correction", lut_ram.blocks()},
                      {"interpolation", interp.bram_blocks()},
                      {"output_fifo", fifo_blocks},
                      {"total", total_blocks},
                      // with the paper's decoder/VGA (4) and keyboard (1) blocks beside them
                      {"fits_device", fits},
                      {"device", fpga.blocks},
                      {"paper_table1", paper_table1_blocks()},
                      {"paper_table1_check",
                       paper_table1_check(lut_ram.blocks(), interp.bram_blocks(), fifo_blocks, interp, fpga)}};
  j["channels"] = cfg.channels;
  nlohmann::json mem = nlohmann::json::object();
  mem["magnification_lut"] = memory_json(1, lut_ram.depth(), lut_ram.width(), lut_ram.footprint());
  const auto& rams = interp.cache_rams();
  if (!rams.empty())
    mem["row_cache"] = memory_json(int(rams.size()), rams[0]->depth(), rams[0]->width(), rams[0]->footprint());
  if (fifo) mem["output_fifo"] = memory_json(1, fifo->depth(), fifo->width_bits(), fifo->footprint());
  j["bram_memories"] = mem;
  // Spartan-II has no hard multipliers: the paper reports its arithmetic as logic (CLBs).
  j["multipliers"] = {{"device", fpga.multipliers},
                      {"total", 0},
                      {"fits_device", true},
                      {"note", "Spartan-II has no hard multipliers: the correction's and the interpolator's "
                               "multipliers are CLB logic (2003 Table 1)"},
                      {"paper_clbs", paper_table1_clbs()}};
  j["fits_device"] = fits;
  j["fits_reason"] = fits ? nlohmann::json(nullptr)
                          : nlohmann::json(std::to_string(total_blocks + fixed_blocks) +
                                           " block RAMs needed (with the decoder/VGA and keyboard's 5), the " +
                                           fpga.name + " has " + std::to_string(fpga.blocks));
  j["latency_clocks"] = models::DistortionUnit::kLatencyClocks + models::InterpolationUnit::kLatencyClocks;
  j["clock_mhz"] = cfg.clock_mhz;
  j["pixel_clock_mhz"] = vga.pixel_clock.mhz;
  j["required_clock_mhz"] = required;
  j["output_fifo"] = output_fifo_json(path, fifo.get());
  j["interp"] = core::to_string(cfg.interp);
  j["swap"] = models::to_string(cfg.swap);
  j["frame_store_kind"] = cfg.frame_dram ? "ddr" : "sram";
  j["frame_store_preset"] = cfg.frame_dram ? nlohmann::json(cfg.frame_dram->cfg.preset) : nlohmann::json(nullptr);
  j["k"] = cfg.correction.k;                     // at boot
  j["k_end"] = regs.peek(LENSVP_REG_K) / 65536.0;  // in the K register at the end (keys step it)
  const FirmwareReport fw = firmware_report();
  if (has_firmware()) {
    // Booted: the boot returned (the image's first wfi) and the firmware said so (FW_STATUS.BOOTED).
    const bool booted = fw.booted && (regs.peek(LENSVP_REG_FW_STATUS) & LENSVP_FW_STATUS_BOOTED);
    // (when a verdict ended the run - a test image's PASS, a trap - its line says what happened)
    if (!booted && !run_end())
      SC_REPORT_WARNING("lensvp/firmware",
                        "the firmware did not boot (no FW_STATUS.BOOTED): the unit was never configured, every frame "
                        "is black (counters.rv32.traps and last_trap say whether it trapped)");
    j["firmware"] = {{"booted", booted},
                     {"boot_us", booted ? nlohmann::json(fw.boot_done.to_seconds() * 1e6) : nlohmann::json(nullptr)},
                     {"bus_accesses", fw.bus_accesses},
                     {"interrupts", fw.interrupts},
                     {"vsyncs", fw.state.vsyncs},
                     {"input_frames", fw.state.in_frames},
                     {"keys", fw.state.keys},
                     {"keys_ignored", fw.state.keys_ignored},
                     {"k_refused", fw.state.k_refused},
                     {"k_final", fw.state.k_q16 / 65536.0},
                     {"fw_status", regs.peek(LENSVP_REG_FW_STATUS)},
                     {"status", regs.peek(LENSVP_REG_STATUS)},
                     {"mode", rv32 ? "image" : "host"}};
  }
  if (rv32) {
    const std::uint64_t total = rv32->clock().cycles_in(sc_core::sc_time_stamp());
    auto& f = j["firmware"];
    f["image"] = image->path;
    f["cpu_mhz"] = cfg.cpu_mhz;
    f["instructions"] = rv32->instructions();
    f["cycles"] = rv32->busy_cycles();
    // (the core may have run up to a quantum past the run's end: its load is at most 1)
    f["cpu_load"] = total ? std::min(1.0, double(rv32->busy_cycles()) / double(total)) : 0.0;
    // The firmware's own record of the exception that stopped it (sw/include/lensvp_boot.h).
    f["last_trap"] = fw.last_trap ? nlohmann::json{{"mcause", fw.last_trap->mcause},
                                                   {"mepc", models::hex32(fw.last_trap->mepc)},
                                                   {"mtval", models::hex32(fw.last_trap->mtval)}}
                                  : nlohmann::json(nullptr);
    f["unit_ran"] = regs.ever_running();
    f["locked_up"] = rv32->locked_up();
    f["irq_latency_ns"] = {{"worst", rv32->worst_latency().to_seconds() * 1e9},
                           {"mean", rv32->mean_latency().to_seconds() * 1e9},
                           {"samples", rv32->latency_samples()}};
  }
}

void Rc100::summary(std::ostream& os, const nlohmann::json& j) const {
  os << std::fixed << std::setprecision(2) << "  interpolator " << j["interp"].get<std::string>() << ": "
     << std::setprecision(3) << j["framestore_reads_per_pixel"].get<double>() << " frame-store reads/pixel, three-point "
     << j["three_point_pixels"].get<std::uint64_t>() << "; " << sustainable_phrase(j) << ", needs "
     << std::setprecision(2) << j["required_clock_mhz"].get<double>()
     << " MHz (runs at " << cfg.clock_mhz << ")\n"
     << "  display path: " << display_path_line(path, fifo.get(), vga.pixel_clock.mhz) << "\n";
  if (const models::DramBanks* d = frame_store.dram()) {
    nlohmann::json m;
    d->publish(m);
    os << "  frame store: " << m["preset"].get<std::string>() << " DRAM, " << std::setprecision(1)
       << m["ports"][0]["gbps"].get<double>() * 1e3 << " MB/s written, " << m["ports"][1]["gbps"].get<double>() * 1e3
       << " MB/s read (" << std::setprecision(2) << 100.0 * m["efficiency"].get<double>() << " % of its "
       << m["peak_gbps"].get<double>() << " GB/s), row hits " << 100.0 * m["row_hit_rate"].get<double>() << " %, "
       << m["late_lines"].get<std::uint64_t>() << " of " << m["lines"].get<std::uint64_t>()
       << " lines late (worst " << std::setprecision(1) << m["worst_late_ns"].get<double>() << " ns past "
       << m["read_ahead_ns"].get<double>() << " ns of read-ahead)\n";
  }
  os
     << "  block RAMs: correction " << lut_ram.blocks() << ", interpolation " << interp.bram_blocks()
     << (fifo ? ", output FIFO " + fifo_blocks_phrase(*fifo) : std::string()) << " of " << fpga.blocks;
  const nlohmann::json& check = j["bram_blocks"]["paper_table1_check"];
  if (check["reproduced"].get<bool>()) {
    os << ": the paper's Table 1 (1 and 3; with decoder/VGA 4 and keyboard 1, 9 of 14)\n";
  } else {
    os << " (paper's Table 1: 1 and 3; differs:";
    const char* sep = " ";
    for (const char* m : {"correction", "interpolation", "total"})
      if (!check[m]["same"].get<bool>() && check[m].contains("brief")) {
        os << sep << m << " " << check[m]["model"].get<int>() << " (" << check[m]["brief"].get<std::string>() << ")";
        sep = "; ";
      }
    os << ")\n";
  }
}

void Rc100::summary_tail(std::ostream& os, const nlohmann::json& j) const {
  if (!has_firmware()) return;
  const auto& f = j["firmware"];  // (report() made it: the summary reads what --stats says)
  if (f["booted"].get<bool>())
    os << std::fixed << "  firmware: booted in " << std::setprecision(1) << f["boot_us"].get<double>() << " us (";
  else
    os << "  firmware: did NOT boot (FW_STATUS 0x" << std::hex << f["fw_status"].get<std::uint32_t>() << std::dec
       << ", BOOTED never set; the unit was never configured) (";
  os << std::fixed << f["bus_accesses"].get<std::uint64_t>() << " bus accesses in all), " << f["interrupts"].get<std::uint64_t>()
     << " interrupts, " << f["keys"].get<std::uint64_t>() << " keys";
  if (const auto ignored = f["keys_ignored"].get<std::uint64_t>())
    os << " (" << ignored << " neither + nor -: ignored)";
  os << ", " << f["k_refused"].get<std::uint64_t>()
     << " k refused, k now " << std::setprecision(4) << f["k_final"].get<double>() << "\n";
  if (rv32) {
    // What went wrong, said without any --fail-on-* (those end the run with their own line).
    std::string wrong;
    const auto also = [&wrong](const std::string& what) { wrong += (wrong.empty() ? "" : "; ") + what; };
    for (const std::string& name : status_error_names(f["status"].get<std::uint32_t>())) also(name + " set");
    if (!f["unit_ran"].get<bool>() && image->find("lensvp_fw"))  // (a test image need not run it)
      also("the correction unit never ran");
    const double frames = std::max(1.0, double(j["output_frames"].get<std::uint64_t>()));
    if (f["interrupts"].get<std::uint64_t>() / frames > kStormInterrupts && f["cpu_load"].get<double>() > 0.5)
      also("an interrupt storm (" + std::to_string(f["interrupts"].get<std::uint64_t>()) + " interrupts, load " +
           std::to_string(int(100 * f["cpu_load"].get<double>())) + " %)");
    if (f["locked_up"].get<bool>())
      also("the core stopped at a double trap (nested exceptions: the trap handler itself faults; counters.rv32.last_trap)");
    if (!f["last_trap"].is_null())
      also("it stopped at an exception (lensvp_last_trap: mcause " +
           std::to_string(f["last_trap"]["mcause"].get<std::uint32_t>()) + ", mepc " +
           f["last_trap"]["mepc"].get<std::string>() + ")");
    if (!wrong.empty())
      os << "  firmware trouble: " << wrong << " (--fail-on-trap / --fail-on-error / --fail-on-hang end a run on these)\n";
    os << "  rv32 core (" << image->path << "): " << f["instructions"].get<std::uint64_t>() << " instructions, "
       << f["cycles"].get<std::uint64_t>() << " cycles at " << std::setprecision(2) << cfg.cpu_mhz << " MHz, load "
       << std::setprecision(3) << 100.0 * f["cpu_load"].get<double>() << " %, interrupt latency worst "
       << std::setprecision(0) << f["irq_latency_ns"]["worst"].get<double>() << " ns, mean "
       << f["irq_latency_ns"]["mean"].get<double>() << " ns\n";
  }
}

}  // namespace lensvp::platform
