#include "rc100/rc100.h"

#include "lensvp_regs.h"

#include <cmath>
#include <iostream>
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
      frame_store("frame_store", kWidth, kHeight, 3, core_clock, c.swap),
      decoder("decoder", std::make_shared<models::FrameSource>(c.input), frame_store),
      dac("dac", vga, 3),
      interp("interp", core_clock, vga, frame_store, c.interp, fpga, path),
      pipeline("pipeline", core_clock, regs, lut_ram, frame_store, dac, c.frames),
      bus("bus"),
      irq("irq") {
  // Video path.
  if (!c.out_dir.empty()) dac.set_output_dir(c.out_dir);
  decoder.out.bind(frame_store.write_port);
  interp.frame_read.bind(frame_store.read_port);
  pipeline.coords_out.bind(interp.coords_in);
  if (path.lockstep()) {
    interp.pixels_out.bind(dac.in);
  } else {
    fifo = std::make_unique<models::OutputFifo>("output_fifo", path.fifo_depth, 3, core_clock,
                                                models::display_raster(vga), vga.frame_period(), fpga);
    interp.pixels_out.bind(fifo->in);
    fifo->out.bind(dac.in);
    pipeline.set_decoupled(true);
  }
  regs.irq.bind(irq);

  // Control bus: the boot master or the firmware CPU reaches registers and block RAMs.
  if (c.firmware) {
    std::ostream* trace = nullptr;
    if (c.trace_bus == "-") {
      trace = &std::cerr;
    } else if (!c.trace_bus.empty()) {
      trace_file = std::make_unique<std::ofstream>(c.trace_bus);
      if (!*trace_file) throw std::invalid_argument("cannot write the bus trace '" + c.trace_bus + "'");
      trace = trace_file.get();
    }
    cpu = std::make_unique<FirmwareCpu>("cpu", core_clock, firmware_config(c), trace);
    cpu->bus.bind(bus.target);
    cpu->irq.bind(irq);
    keyboard = std::make_unique<Keyboard>("keyboard", regs, c.keys);
  } else {
    boot = std::make_unique<BootMaster>(
        "boot", BootMaster::Settings{core::make_pipeline_params(sized(c.correction)), c.interp,
                                     c.swap == models::SwapPolicy::vsync});
    boot->bus.bind(bus.target);
  }
  bus.initiator.bind(regs.bus);
  bus.initiator.bind(lut_ram.port_a);
  bus.map(0, LENSVP_REGS_BASE, 4u * LENSVP_REG_COUNT, "regs");
  bus.map(1, LENSVP_LUT_BASE, lut_ram.size_bytes(), "lut_ram");
  auto tie = [this](tlm::tlm_target_socket<>& port) {
    tie_offs.push_back(std::make_unique<models::TieOff>(sc_core::sc_gen_unique_name("tie_off")));
    tie_offs.back()->socket.bind(port);
  };
  pipeline.lut_port.bind(lut_ram.port_b);
  for (std::size_t i = 0; i < interp.cache_rams().size(); ++i) {
    auto& ram = *interp.cache_rams()[i];
    if (i == 0) {  // debug window onto the (first) row cache
      bus.initiator.bind(ram.port_a);
      bus.map(2, LENSVP_CACHE_BASE, ram.size_bytes(), "row_cache");
    } else {
      tie(ram.port_a);
    }
    tie(ram.port_b);
  }

  // Interrupt sources and counters.
  decoder.on_frame_end = [this](int, sc_core::sc_time) {
    regs.count_in_frame();
    regs.raise(LENSVP_IRQ_IN_FRAME_END);
  };
  dac.on_frame = [this](const models::DisplayedFrame& f) {
    regs.count_out_frame();
    if (f.underruns) regs.add_underruns(std::uint32_t(f.underruns));
    if (f.torn) regs.count_torn();
    regs.raise(LENSVP_IRQ_VSYNC);
  };
  pipeline.on_latch = [this](const models::ControlRegs::Config& r) {
    interp.set_variant(r.interp == LENSVP_INTERP_FOUR     ? core::InterpVariant::four
                       : r.interp == LENSVP_INTERP_CACHE2 ? core::InterpVariant::cache2
                                                          : core::InterpVariant::cache1);
    frame_store.set_policy(r.swap ? models::SwapPolicy::vsync : models::SwapPolicy::immediate);
  };
}

}  // namespace lensvp::platform
