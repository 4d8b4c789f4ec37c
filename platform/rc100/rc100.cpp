#include "rc100/rc100.h"
#include "output_fifo/couple_display.h"
#include "common/hex.h"
#include "common/quantum.h"

#include "lensvp_boot.h"
#include "lensvp_regs.h"
#include "rc100/bus_trace.h"

#include <elf.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <cstring>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace lensvp::platform {

namespace {
core::CorrectionConfig sized(core::CorrectionConfig c) {
  c.width = Rc100::kWidth;
  c.height = Rc100::kHeight;
  return c;
}
models::DisplayPath rc100_path(const Rc100Config& c) {
  return models::display_path(c.clock_mhz, models::VgaTiming{}.pixel_clock.mhz, c.output_fifo, "interpolation unit");
}
// Lock-step, the DAC's pixel clock is the core clock / N (one clock domain).
models::VgaTiming rc100_vga(const Rc100Config& c, const models::DisplayPath& p) {
  models::VgaTiming v;
  if (p.lockstep()) v.pixel_clock.mhz = c.clock_mhz / p.clocks_per_pixel;
  return v;
}
}  // namespace

lensvp_fw_config firmware_config(const Rc100Config& c) {
  const core::PipelineParams p = core::make_pipeline_params(sized(c.correction));  // validates
  lensvp_fw_config f;
  lensvp_fw_default_config(&f);
  f.width = Rc100::kWidth;
  f.height = Rc100::kHeight;
  f.norm_mode = c.correction.norm == core::Normalisation::edge ? LENSVP_FW_NORM_EDGE : LENSVP_FW_NORM_CORNER;
  f.cx2 = p.cx2;
  f.cy2 = p.cy2;
  f.k_q16 = p.k_q16;
  f.k_step_q16 = static_cast<std::uint32_t>(std::lround(c.k_step * 65536.0));
  f.interp = c.interp == core::InterpVariant::four     ? LENSVP_INTERP_FOUR
             : c.interp == core::InterpVariant::cache2 ? LENSVP_INTERP_CACHE2
                                                       : LENSVP_INTERP_CACHE1;
  f.swap_vsync = c.swap == models::SwapPolicy::vsync;
  f.fault_enable_before_lut = c.fw_fault_enable_before_lut;
  return f;
}

Rc100::Rc100(sc_core::sc_module_name name, const Rc100Config& c)
    : sc_module(name),
      cfg(c),
      core_clock{"fpga_core", c.clock_mhz},
      path(rc100_path(c)),
      vga(rc100_vga(c, path)),
      fpga(models::spartan2_xc2s200()),
      regs("regs", core_clock),
      lut_ram("lut_ram", fpga, core::MagnificationLut::kEntries, core::MagnificationLut::kStoredBits, core_clock),
      frame_store("frame_store", kWidth, kHeight, c.channels, core_clock, c.swap, models::FrameStore::kBankStride,
                  c.frame_dram),
      decoder("decoder", std::make_shared<models::FrameSource>(
                             c.input, cv::Size(models::kPalActiveWidth, models::kPalActiveHeight), 4.0 / 3.0, c.input_ahead),
              frame_store),
      dac("dac", vga, c.channels),
      interp("interp", core_clock, vga, frame_store, c.interp, fpga, path),
      pipeline("pipeline", core_clock, lut_ram, vga, c.frames),
      bus("bus"),
      irq("irq"),
      mtip("mtip"),
      msip("msip") {
  // Video path.
  if (!c.out_dir.empty()) dac.set_output_dir(c.out_dir);
  using models::bind_checked;
  bind_checked(decoder.out, frame_store.write_port, checkers, "check_decoder_store");
  bind_checked(interp.frame_read, frame_store.read_port, checkers, "check_interp_store");
  bind_checked(pipeline.coords_out, interp.coords_in, checkers, "check_pipeline_interp");
  bind_checked(pipeline.frame_end, dac.vsync_in, checkers, "check_pipeline_dac");
  // Side-band wires (common/sideband.h): the bank multiplexer, and the datapath's view of the
  // registers (latched fields, STATUS, frame counters and their interrupts).
  bind_checked(decoder.select, frame_store.input_select, checkers, "check_decoder_banks");
  bind_checked(pipeline.bank_port, frame_store.output_select, checkers, "check_pipeline_banks");
  bind_checked(pipeline.regs_port, regs.datapath, checkers, "check_pipeline_regs");
  bind_checked(decoder.frame_done, regs.decoder_in, checkers, "check_decoder_regs");
  bind_checked(dac.frame_shown, regs.display_in, checkers, "check_dac_regs");
  fifo = models::couple_display(path, interp.pixels_out, dac.in, c.channels, core_clock, vga, fpga, checkers);
  pipeline.set_decoupled(fifo != nullptr);
  regs.irq.bind(irq);

  // Control bus: the boot master or the firmware CPU reaches registers and block RAMs.
  if (c.firmware) {
    std::ostream* trace = nullptr;
    if (c.trace_bus == "-") {
      trace = &std::cerr;
    } else if (!c.trace_bus.empty()) {
      try {
        trace_file = std::make_unique<fileio::OutputFile>(c.trace_bus);
      } catch (const std::runtime_error& e) {
        throw std::invalid_argument(std::string("--trace-bus: ") + e.what());
      }
      trace = &trace_file->stream();
    }
    if (c.firmware_image.empty()) {
      cpu = std::make_unique<FirmwareCpu>("cpu", core_clock, firmware_config(c), trace);
      bind_checked(cpu->bus, bus.target, checkers, "check_cpu_bus");
      cpu->irq.bind(irq);
      cpu->on_access = [this](sc_core::sc_time at, sc_core::sc_time done, bool write, std::uint32_t addr,
                              std::uint32_t value) { cpu_access_(at, done, write, addr, value); };
      cpu->on_handler = [this](bool entered, sc_core::sc_time at) { cpu_state_(entered, at); };
    } else {
      load_image(c, trace);
    }
    keyboard = std::make_unique<Keyboard>("keyboard", c.keys);
    bind_checked(keyboard->out, regs.key_in, checkers, "check_keyboard_regs");
  } else {
    boot = std::make_unique<BootMaster>(
        "boot", BootMaster::Settings{core::make_pipeline_params(sized(c.correction)), c.interp,
                                     c.swap == models::SwapPolicy::vsync});
    bind_checked(boot->bus, bus.target, checkers, "check_boot_bus");
  }
  bus.connect("regs", regs.bus, checkers, "check_bus_regs");
  bus.connect("lut_ram", lut_ram.port_a, checkers, "check_bus_lut");
  bus.map("regs", LENSVP_REGS_BASE, 4u * LENSVP_REG_COUNT, "regs");
  bus.map("lut_ram", LENSVP_LUT_BASE, lut_ram.size_bytes(), "lut_ram");
  auto tie = [this](tlm::tlm_target_socket<>& port) {
    tie_offs.push_back(std::make_unique<models::TieOff>(sc_core::sc_gen_unique_name("tie_off")));
    models::bind_checked(tie_offs.back()->socket, port, checkers, sc_core::sc_gen_unique_name("check_tie_off"));
  };
  bind_checked(pipeline.lut_port, lut_ram.port_b, checkers, "check_pipeline_lut");
  for (std::size_t i = 0; i < interp.cache_rams().size(); ++i) {
    auto& ram = *interp.cache_rams()[i];
    if (i == 0) {  // debug window onto the (first) row cache
      bus.connect("row_cache", ram.port_a, checkers, "check_bus_row_cache");
      bus.map("row_cache", LENSVP_CACHE_BASE, ram.size_bytes(), "row_cache");
    } else {
      tie(ram.port_a);
    }
    tie(ram.port_b);
  }
  if (rv32) {  // the core's own memory and timer, its console and its test finisher
    bus.connect("code_ram", code_ram->port, checkers, "check_bus_code_ram");
    bus.connect("clint", clint->bus, checkers, "check_bus_clint");
    bus.connect("finisher", finisher->bus, checkers, "check_bus_finisher");
    bus.connect("uart", uart->bus, checkers, "check_bus_uart");
    bus.connect("watchdog", watchdog->bus, checkers, "check_bus_watchdog");
    bus.map("code_ram", kCodeRamBase, kCodeRamSize, "code_ram");
    bus.map("clint", kClintBase, models::Clint::kSize, "clint");
    bus.map("finisher", kFinisherBase, models::TestFinisher::kSize, "finisher");
    bus.map("uart", kUartBase, models::Uart::kSize, "uart");
    bus.map("watchdog", kWatchdogBase, models::Watchdog::kSize, "watchdog");
  }
  if (c.fail_on_error)
    regs.on_error.attach([this](std::uint32_t bits) {
      if (hw_error_) return;
      hw_error_ = HwError{bits, sc_core::sc_time_stamp()};
      sc_core::sc_stop();
    });

  pipeline.on_latch.attach([this](const models::ControlRegs::Config& r) { k_latched_(r.k_q16 / 65536.0); });
}

// The rv32 image in the code RAM (program headers), the run's configuration in its boot block,
// the core wired to the bus and the interrupt lines.
void Rc100::load_image(const Rc100Config& c, std::ostream* trace) {
  static_assert(sizeof(lensvp_boot_block) == 44 && sizeof(lensvp_fw_state) == 32,
                "the image's structs (ilp32) have the host's layout: 32-bit fields only");
  image = std::make_unique<rv32::ElfImage>(rv32::ElfImage::read(c.firmware_image));
  image->check_fits(kCodeRamBase, kCodeRamSize);
  code_ram = std::make_unique<models::CodeRam>("code_ram", kCodeRamSize, models::Clock{"cpu", c.cpu_mhz});
  for (const auto& seg : image->segments) {
    std::uint8_t* at = code_ram->data() + (seg.addr - kCodeRamBase);
    if (!seg.bytes.empty()) std::memcpy(at, seg.bytes.data(), seg.bytes.size());  // (a NOLOAD segment has none)
    std::memset(at + seg.bytes.size(), 0, seg.mem_size - seg.bytes.size());
  }
  if (c.fw_boot_block) {
    const rv32::ElfImage::Symbol* s = image->find("lensvp_boot_block");
    if (!s || s->size < sizeof(lensvp_boot_block) || !image->symbols.count("lensvp_fw"))
      throw std::invalid_argument(c.firmware_image +
                                  ": no lensvp_boot_block/lensvp_fw symbols (a stripped image, or not built from sw/ "
                                  "with sw/hal/lensvp_rv32.ld): it cannot take the run's configuration");
    // The symbol is the ELF's word: it must lie wholly in the code RAM before anything is copied there.
    if (s->addr < kCodeRamBase || std::uint64_t(s->addr - kCodeRamBase) + sizeof(lensvp_boot_block) > kCodeRamSize) {
      std::ostringstream m;
      m << c.firmware_image << ": symbol lensvp_boot_block at 0x" << std::hex << s->addr << std::dec << " ("
        << sizeof(lensvp_boot_block) << " bytes) is not inside the code RAM [0x" << std::hex << kCodeRamBase << ", 0x"
        << kCodeRamBase + kCodeRamSize - 1 << "]: a damaged or foreign image";
      throw std::invalid_argument(m.str());
    }
    lensvp_boot_block b{LENSVP_BOOT_MAGIC, firmware_config(c)};
    std::memcpy(code_ram->data() + (s->addr - kCodeRamBase), &b, sizeof b);
  }
  clint = std::make_unique<models::Clint>("clint", models::Clock{"mtime", 1.0}, models::Clock{"cpu", c.cpu_mhz});
  clint->mtip.bind(mtip);
  clint->msip.bind(msip);
  models::Rv32Cpu::Params p;
  p.clock = models::Clock{"cpu", c.cpu_mhz};
  p.ram_base = kCodeRamBase;
  p.ram_size = kCodeRamSize;
  p.reset_pc = image->entry;
  p.stop_on_trap = c.fail_on_trap;
  p.hang_after = sc_core::sc_time(c.fail_on_hang_ms, sc_core::SC_MS);
  rv32 = std::make_unique<models::Rv32Cpu>("rv32", p);
  if (c.memory_protection) protect_ram();
  rv32->on_monitor = [this](const std::string& cmd) -> std::string {
    if (cmd == "help")
      return "  frames          the board's frames so far: output, underruns, input, dropped, torn\n"
             "  stats           every model's published counters so far (as --stats counters)\n";
    if (cmd == "frames") {
      std::ostringstream m;
      m << "at " << std::fixed << std::setprecision(3) << sc_core::sc_time_stamp().to_seconds() * 1e3 << " ms: "
        << regs.peek(LENSVP_REG_OUT_FRAMES) << " output frames, " << dac.underruns() << " underrun pixels, "
        << decoder.frames_written() << " input frames, " << decoder.frames_dropped() << " dropped, "
        << regs.peek(LENSVP_REG_TORN_FRAMES) << " torn\n";
      return m.str();
    }
    if (cmd == "stats") return published_counters(*this).dump(2) + "\n";
    return "";
  };
  finisher = std::make_unique<models::TestFinisher>("finisher", p.clock);
  uart = std::make_unique<models::Uart>("uart", p.clock);
  watchdog = std::make_unique<models::Watchdog>("watchdog", models::Clock{"mtime", 1.0}, p.clock);
  watchdog->on_expire.attach([this](sc_core::sc_time) {
    watchdog_expiry_ = Expiry{CodeAt{rv32->core().pc(), rv32->core().reg(1)}, rv32->handler_cause()};
  });
  if (c.console.empty()) {
    console = std::make_unique<models::Console>(std::cout, "console| ");
  } else {
    try {
      console_file = std::make_unique<fileio::OutputFile>(c.console);
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(std::string("--console: ") + e.what());
    }
    console = std::make_unique<models::Console>(console_file->stream(), "");
  }
  uart->regs().on_transmit = [this](std::uint8_t b) { console->put(b); };
  if (!c.console_in.empty()) {
    try {
      uart->regs().set_receive_data(fileio::read_bounded(c.console_in, "--console-in", kConsoleInMax));
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(e.what());
    }
  }
  models::bind_checked(rv32->bus, bus.target, checkers, "check_rv32_bus");
  rv32->meip.bind(irq);
  rv32->mtip.bind(mtip);
  rv32->msip.bind(msip);
  rv32->on_device_access = [this, trace](const models::Rv32Cpu::Access& a) {
    if (trace) write_bus_trace(*trace, a.at, a.write, a.addr, a.value, a.ok);
    if (a.write && a.addr == LENSVP_REGS_BASE + LENSVP_REG_CTRL) ctrl_write_at_ = CodeAt{rv32->core().pc(), rv32->core().reg(1)};
    if (a.write && a.addr == kFinisherBase && a.ok) finisher_at_ = CodeAt{rv32->core().pc(), rv32->core().reg(1)};
    cpu_access_(a.at, a.done, a.write, a.addr, a.value);
  };
  rv32->on_sleep_state = [this](bool asleep, sc_core::sc_time at) { cpu_state_(!asleep, at); };
  rv32->on_first_wfi = [this] {
    image_booted_ = true;
    image_boot_done_ = sc_core::sc_time_stamp();
    image_boot_accesses_ = rv32->device_accesses();
  };
  if (c.gdb_port >= 0) rv32->attach_debugger(std::make_unique<rv32::GdbStub>(c.gdb_port));
}

std::vector<ClockDomain> Rc100::clock_domains() const {
  std::vector<ClockDomain> d{
      {core_clock.name, core_clock.mhz, {&regs, &lut_ram, &frame_store, &pipeline, &interp, cpu.get()}},
      {decoder.timing().sample_clock.name, decoder.timing().sample_clock.mhz, {&decoder}},
      {vga.pixel_clock.name, vga.pixel_clock.mhz, {&dac}}};
  if (rv32) {
    d.push_back({rv32->clock().name, rv32->clock().mhz, {rv32.get(), code_ram.get()}});
    d.push_back({clint->timebase().name, clint->timebase().mhz, {clint.get(), watchdog.get()}});
  }
  return d;
}

FirmwareReport Rc100::firmware_report() const {
  FirmwareReport r;
  if (cpu) {
    r.booted = cpu->booted();
    r.boot_result = cpu->boot_result();
    r.boot_done = cpu->boot_done_time();
    r.bus_accesses = cpu->accesses();
    r.boot_accesses = cpu->boot_accesses();
    r.interrupts = cpu->interrupts();
    r.state = lensvp_fw;
  } else if (rv32) {
    auto read = [this](const char* name, void* out, std::size_t n) {
      const rv32::ElfImage::Symbol* s = image->find(name);
      if (s && s->size && s->size < n) n = s->size;  // (an image of an older, shorter struct: the rest 0)
      if (s && s->addr >= kCodeRamBase && s->addr - kCodeRamBase + n <= kCodeRamSize)
        std::memcpy(out, code_ram->data() + (s->addr - kCodeRamBase), n);
    };
    r.booted = image_booted_;
    read("lensvp_boot_result", &r.boot_result, sizeof r.boot_result);
    r.boot_done = image_boot_done_;
    r.bus_accesses = rv32->device_accesses();
    r.boot_accesses = image_boot_accesses_;
    r.interrupts = rv32->external_interrupts();
    read("lensvp_fw", &r.state, sizeof r.state);
    lensvp_trap_record t{};
    read("lensvp_last_trap", &t, sizeof t);
    if (t.mcause || t.mepc || t.mtval) r.last_trap = t;
  }
  return r;
}

void Rc100::finish() {
  if (console) console->flush();
  if (console && console->cut()) {
    std::ostringstream m;
    m << "the console's output was cut at " << console->bytes() << " bytes (" << console->cut() << " more not written)";
    SC_REPORT_WARNING("lensvp/console", m.str().c_str());
  }
  // Both files finished before either is renamed: one that cannot be written leaves neither.
  const std::pair<fileio::OutputFile*, const char*> files[] = {{console_file.get(), "--console"},
                                                              {trace_file.get(), "--trace-bus"}};
  for (bool rename : {false, true})
    for (const auto& [f, option] : files) {
      if (!f) continue;
      try {
        rename ? f->commit() : f->finish();
      } catch (const std::runtime_error& e) {
        throw std::runtime_error(std::string(option) + ": " + e.what());
      }
    }
}

// The RAM's permissions from the image's segments (PF_R/W/X); RAM outside them is data (RW-);
// with the shipped linker script's __stack_bottom, the RAM from the end of the segments below
// it up to it is the stack guard (no access), so an overflow faults before it reaches .bss.
void Rc100::protect_ram() {
  constexpr std::uint8_t r = rv32::Core::kPermR, w = rv32::Core::kPermW, x = rv32::Core::kPermX;
  std::vector<std::uint8_t> g((kCodeRamSize + 3) / 4, std::uint8_t(r | w));
  std::vector<bool> in_segment(g.size(), false);
  for (const auto& seg : image->segments) {
    const std::uint8_t perm = std::uint8_t(((seg.flags & PF_R) ? r : 0) | ((seg.flags & PF_W) ? w : 0) | ((seg.flags & PF_X) ? x : 0));
    for (std::uint32_t a = (seg.addr - kCodeRamBase) / 4; a < (seg.addr - kCodeRamBase + seg.mem_size + 3) / 4; ++a) {
      g[a] = in_segment[a] ? std::uint8_t(g[a] | perm) : perm;  // a granule two segments share: both
      in_segment[a] = true;
    }
  }
  if (const rv32::ElfImage::Symbol* bottom = image->find("__stack_bottom")) {
    std::uint32_t top = 0;  // the end of the last segment below the stack
    for (const auto& seg : image->segments)
      if (seg.addr + seg.mem_size <= bottom->addr) top = std::max(top, seg.addr + seg.mem_size);
    guard_ = {(top + 3) & ~3u, bottom->addr};
    for (std::uint32_t a = guard_.first; a < guard_.second && a - kCodeRamBase < kCodeRamSize; a += 4) g[(a - kCodeRamBase) / 4] = 0;
  }
  rv32->core().set_ram_permissions(std::move(g));
  rv32->describe_denial = [this](const rv32::Core::Denial& d) {
    std::ostringstream m;
    m << std::hex;
    if (d.addr >= guard_.first && d.addr < guard_.second)
      m << "a stack overflow: 0x" << d.addr << " is in the stack guard [0x" << guard_.first << ", 0x" << guard_.second
        << ") below the stack";
    else if (d.access == 'x')
      m << "0x" << d.addr << (image->section_at(d.addr).empty() ? "" : " in " + image->section_at(d.addr))
        << " is not executable (memory protection: only code segments are)";
    else
      m << "0x" << d.addr << (image->section_at(d.addr).empty() ? "" : " in " + image->section_at(d.addr))
        << (d.access == 'w' ? " is read-only" : " is not readable") << " (memory protection, from the ELF's segment flags)";
    return m.str();
  };
}

std::vector<std::string> status_error_names(std::uint32_t status) {
  std::vector<std::string> names;
  for (const auto& [mask, name] : {std::pair{LENSVP_STATUS_ERR_KR2_RANGE, "STATUS.ERR_KR2_RANGE"},
                                   std::pair{LENSVP_STATUS_ERR_NO_LUT, "STATUS.ERR_NO_LUT"},
                                   std::pair{LENSVP_STATUS_ERR_CONFIG, "STATUS.ERR_CONFIG"}})
    if (status & mask) names.push_back(name);
  return names;
}

std::string Rc100::where(std::uint32_t pc, std::optional<std::uint32_t> ra) const {
  std::ostringstream m;
  m << models::hex32(pc);
  const std::string fn = image ? image->function_at(pc) : "";
  const std::string caller = image && ra ? image->function_at(*ra) : "";
  if (!fn.empty()) {
    m << " (" << fn << "+0x" << pc - image->find(fn)->addr;
    if (!caller.empty() && caller != fn) m << ", ra " << caller << "+0x" << *ra - image->find(caller)->addr;
    m << ")";
  }
  return m.str();
}

std::string Rc100::in_handler(std::optional<std::uint32_t> mcause) const {
  return mcause ? ", in the " + models::Rv32Cpu::cause_name(*mcause) + " handler" : ", not in a trap handler";
}

std::optional<RunEnd> Rc100::run_end() const {
  auto ms = [](const sc_core::sc_time& t) {
    std::ostringstream m;
    m << std::fixed << std::setprecision(3) << t.to_seconds() * 1e3 << " ms";
    return m.str();
  };
  using models::hex32;
  auto symbol = [this](std::uint32_t pc) { return image ? image->function_at(pc) : std::string(); };
  RunEnd e;
  if (rv32 && rv32->fault()) {
    const models::Rv32Cpu::Fault& f = *rv32->fault();
    e.result = "trap";
    e.exit_status = kExitTrap;
    std::ostringstream m;
    m << "firmware trap: " << f.cause << " at pc " << where(f.pc, f.ra) << ", mcause " << f.mcause << ", mtval "
      << hex32(f.mtval);
    if (!f.detail.empty()) m << " (" << f.detail << ")";
    m << " - " << f.why << " [at " << ms(f.at) << "]";
    e.line = m.str();
    e.detail = {{"cause", f.cause}, {"mcause", f.mcause}, {"pc", hex32(f.pc)},     {"symbol", symbol(f.pc)},
                {"mtval", hex32(f.mtval)}, {"why", f.why},   {"detail", f.detail}, {"at_ms", f.at.to_seconds() * 1e3}};
    return e;
  }
  if (rv32 && rv32->hang()) {
    const models::Rv32Cpu::Hang& h = *rv32->hang();
    e.result = "hang";
    e.exit_status = kExitHang;
    std::ostringstream m;
    m << std::fixed << std::setprecision(1) << "firmware hang: the core has not slept (wfi) for "
      << h.awake.to_seconds() * 1e3 << " ms - at pc " << where(h.pc, h.ra) << in_handler(h.handler) << "; "
      << h.interrupts << (h.interrupts == 1 ? " interrupt" : " interrupts") << " taken meanwhile";
    if (h.interrupts >= kStormInterrupts) m << " (an interrupt storm: one never acknowledged is taken again at once)";
    m << " [at " << ms(h.at) << "]";
    e.line = m.str();
    e.detail = {{"pc", hex32(h.pc)},
                {"symbol", symbol(h.pc)},
                {"handler", h.handler ? nlohmann::json(models::Rv32Cpu::cause_name(*h.handler)) : nlohmann::json(nullptr)},
                {"interrupts", h.interrupts},
                {"awake_ms", h.awake.to_seconds() * 1e3},
                {"at_ms", h.at.to_seconds() * 1e3}};
    return e;
  }
  if (watchdog && watchdog->expired()) {
    e.result = "watchdog";
    e.exit_status = kExitWatchdog;
    std::ostringstream m;
    m << "watchdog expired: not kicked for " << watchdog->timeout_ticks() << " us (TIMEOUT)";
    if (watchdog_expiry_) m << " - the core at pc " << where(watchdog_expiry_->at) << in_handler(watchdog_expiry_->handler);
    m << " [at " << ms(*watchdog->expired()) << "]";
    e.line = m.str();
    e.detail = {{"pc", watchdog_expiry_ ? nlohmann::json(hex32(watchdog_expiry_->at.pc)) : nlohmann::json(nullptr)},
                {"symbol", watchdog_expiry_ ? nlohmann::json(symbol(watchdog_expiry_->at.pc)) : nlohmann::json(nullptr)},
                {"timeout_us", watchdog->timeout_ticks()},
                {"kicks", watchdog->kicks()},
                {"at_ms", watchdog->expired()->to_seconds() * 1e3}};
    return e;
  }
  if (hw_error_) {
    std::string bits;
    for (const std::string& name : status_error_names(hw_error_->bits)) bits += (bits.empty() ? "" : ", ") + name;
    e.result = "error";
    e.exit_status = kExitHwError;
    std::ostringstream m;
    m << "hardware error: " << bits << " set after " << regs.peek(LENSVP_REG_OUT_FRAMES) << " output frames [at "
      << ms(hw_error_->at) << "]";
    if (ctrl_write_at_) m << "; the last CTRL write was at pc " << where(*ctrl_write_at_);
    e.line = m.str();
    e.detail = {{"status_bits", bits}, {"status", hex32(regs.peek(LENSVP_REG_STATUS))}, {"at_ms", hw_error_->at.to_seconds() * 1e3},
                {"ctrl_write_pc", ctrl_write_at_ ? nlohmann::json(hex32(ctrl_write_at_->pc)) : nlohmann::json(nullptr)}};
    return e;
  }
  if (finisher && finisher->verdict()) {
    const models::TestFinisher::Verdict& v = *finisher->verdict();
    e.result = v.pass ? "pass" : "fail";
    e.exit_status = v.pass ? 0 : kExitFirmwareFail;
    std::ostringstream m;
    m << "firmware " << (v.pass ? "PASS" : "FAIL");
    if (!v.pass) m << " with code " << v.code;
    if (finisher_at_) m << " from pc " << where(*finisher_at_);
    m << " [at " << ms(v.at) << "]";
    e.line = m.str();
    e.detail = {{"code", v.code}, {"at_ms", v.at.to_seconds() * 1e3},
                {"pc", finisher_at_ ? nlohmann::json(hex32(finisher_at_->pc)) : nlohmann::json(nullptr)}};
    return e;
  }
  if (cfg.require_verdict) {
    e.result = "no_verdict";
    e.exit_status = kExitNoVerdict;
    std::ostringstream m;
    m << "no verdict: the run ended after " << regs.peek(LENSVP_REG_OUT_FRAMES)
      << " output frames without the firmware's PASS or FAIL (the test finisher at 0x" << std::hex << kFinisherBase << ")";
    e.line = m.str();
    return e;
  }
  if (cfg.fail_on_error && !regs.ever_running()) {
    e.result = "error";
    e.exit_status = kExitHwError;
    e.line = "hardware error: the correction unit never ran (STATUS.RUNNING never set: CTRL.ENABLE was " +
             std::string(ctrl_write_at_ ? "written, last at pc " + where(*ctrl_write_at_) + ", but never with a good configuration"
                                        : "never written") +
             ")";
    e.detail = {{"status", hex32(regs.peek(LENSVP_REG_STATUS))}, {"never_ran", true}};
    return e;
  }
  return std::nullopt;
}

// The devices' models and the firmware's header agree on the registers.
static_assert(models::TestFinisher::kPass == LENSVP_FINISHER_PASS && models::TestFinisher::kFail == LENSVP_FINISHER_FAIL &&
              models::TestFinisher::kSize == LENSVP_FINISHER_SIZE);
static_assert(models::Watchdog::kCtrl == LENSVP_WDT_CTRL && models::Watchdog::kTimeout == LENSVP_WDT_TIMEOUT &&
              models::Watchdog::kKick == LENSVP_WDT_KICK && models::Watchdog::kRemaining == LENSVP_WDT_REMAINING &&
              models::Watchdog::kKickKey == LENSVP_WDT_KICK_KEY && models::Watchdog::kSize == LENSVP_WDT_SIZE);
static_assert(models::Uart::kSize == LENSVP_UART_SIZE && uart::kLsr == LENSVP_UART_LSR &&
              uart::kLsrThre == LENSVP_UART_LSR_THRE && uart::kLsrDr == LENSVP_UART_LSR_DR &&
              uart::kLcrDlab == LENSVP_UART_LCR_DLAB);

void Rc100::start_of_simulation() { models::warn_if_quantum_exceeds(vga.line_period(), name()); }

}  // namespace lensvp::platform
