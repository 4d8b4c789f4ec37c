// The RC100 board (Gribbon, Johnston & Bailey 2003): what is instantiated, how it is wired,
// which clock drives what.
//
//   PAL decoder --(write port)--> frame store (2 single-port SRAM banks) --(read port)-->
//   interpolation unit <--(scanlines of coordinates)-- distortion pipeline (scan master)
//   interpolation unit --(scanlines of pixels)--> VGA DAC, or with --output-fifo N:
//   interpolation unit --(scanlines of pixels)--> output FIFO --(scanlines of pixels)--> VGA DAC
//   boot master or firmware CPU --> router --> control registers | LUT block RAM | row-cache block RAM
//
// Clocks: the FPGA core clock (default 25.175 MHz, the VGA pixel clock, as on the board)
// drives the SRAM banks, the pipeline and the interpolator; the decoder delivers samples at
// 13.5 MHz.  Without an output FIFO (the paper's design) the DAC is clocked from the core
// clock: the core clock is N times the pixel clock (N = 1 on the board) and the path runs in
// lock-step with the scan; any other core clock is refused.  With a FIFO the DAC runs at
// 25.175 MHz and the FIFO crosses the clock domains.
#pragma once

#include <fstream>
#include <memory>
#include <string>

#include "block_ram/block_ram.h"
#include "common/tie_off.h"
#include "control_regs/control_regs.h"
#include "distortion_pipeline/distortion_unit.h"
#include "frame_store/frame_store.h"
#include "interp_cache/interp_unit.h"
#include "output_fifo/output_fifo.h"
#include "rc100/boot_master.h"
#include "rc100/fw_cpu.h"
#include "rc100/keyboard.h"
#include "router/router.h"
#include "vga_dac/vga_dac.h"
#include "video_decoder/video_decoder.h"

namespace lensvp::platform {

struct Rc100Config {
  std::string input;  // "" or "@pattern": built-in test pattern; else image or video file
  int frames = 60;    // output frames to simulate
  core::CorrectionConfig correction;  // k, centre, normalisation (width/height: 640x480)
  core::InterpVariant interp = core::InterpVariant::cache1;
  double clock_mhz = 25.175;
  int output_fifo = 0;  // pixels between the interpolator and the DAC; 0: none (lock-step)
  models::SwapPolicy swap = models::SwapPolicy::immediate;
  std::string out_dir;  // PNG per displayed frame when set

  // Boot: false - the BootMaster pokes the registers itself; true - the firmware CPU runs
  // the C firmware (sw/), which boots the hardware and serves its interrupts.
  bool firmware = false;
  double k_step = 0.05;               // firmware: k change per '+' / '-' key press
  std::vector<KeyEvent> keys;         // keyboard input (firmware mode)
  std::string trace_bus;              // firmware: log every bus access here ("-": stderr)
  bool fw_fault_enable_before_lut = false;  // test: firmware enables before loading the LUT
};

// The firmware's boot configuration for a board configuration (k, centre, interpolator...).
lensvp_fw_config firmware_config(const Rc100Config& c);

class Rc100 : public sc_core::sc_module {
 public:
  static constexpr int kWidth = 640, kHeight = 480;

  explicit Rc100(sc_core::sc_module_name name, const Rc100Config& cfg);

  const Rc100Config cfg;
  models::Clock core_clock;
  models::DisplayPath path;  // lock-step (N core clocks a pixel) or through the output FIFO
  models::VgaTiming vga;
  models::BramDevice fpga;

  models::ControlRegs regs;
  models::BlockRam lut_ram;
  models::FrameStore frame_store;
  models::VideoDecoder decoder;
  models::VgaDac dac;
  models::InterpolationUnit interp;
  std::unique_ptr<models::OutputFifo> fifo;  // with --output-fifo N
  models::DistortionUnit pipeline;
  models::Router bus;
  std::unique_ptr<BootMaster> boot;  // without firmware
  std::unique_ptr<std::ofstream> trace_file;
  std::unique_ptr<FirmwareCpu> cpu;  // with firmware
  std::unique_ptr<Keyboard> keyboard;
  sc_core::sc_signal<bool, sc_core::SC_MANY_WRITERS> irq;  // written from whichever process raises it
  std::vector<std::unique_ptr<models::TieOff>> tie_offs;  // unused block-RAM ports
};

}  // namespace lensvp::platform
