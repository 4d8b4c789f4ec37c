#include "rc100/rc100.h"

#include "lensvp_regs.h"

namespace lensvp::platform {

namespace {
core::CorrectionConfig sized(core::CorrectionConfig c) {
  c.width = Rc100::kWidth;
  c.height = Rc100::kHeight;
  return c;
}
}  // namespace

Rc100::Rc100(sc_core::sc_module_name name, const Rc100Config& c)
    : sc_module(name),
      cfg(c),
      core_clock{"fpga_core", c.clock_mhz},
      fpga(models::spartan2_xc2s200()),
      regs("regs", core_clock),
      lut_ram("lut_ram", fpga, core::MagnificationLut::kEntries, core::MagnificationLut::kStoredBits, core_clock),
      frame_store("frame_store", kWidth, kHeight, 3, core_clock, c.swap),
      decoder("decoder", std::make_shared<models::FrameSource>(c.input), frame_store),
      dac("dac", vga, 3),
      interp("interp", core_clock, vga, frame_store, c.interp, fpga),
      pipeline("pipeline", core_clock, regs, lut_ram, frame_store, dac, c.frames),
      bus("bus"),
      boot("boot", BootMaster::Settings{core::make_pipeline_params(sized(c.correction)), c.interp,
                                        c.swap == models::SwapPolicy::vsync}),
      irq("irq") {
  // Video path.
  if (!c.out_dir.empty()) dac.set_output_dir(c.out_dir);
  decoder.out.bind(frame_store.write_port);
  interp.frame_read.bind(frame_store.read_port);
  pipeline.coords_out.bind(interp.coords_in);
  interp.pixels_out.bind(dac.in);
  regs.irq.bind(irq);

  // Control bus: the boot master (later the firmware CPU) reaches registers and block RAMs.
  boot.bus.bind(bus.target);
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
