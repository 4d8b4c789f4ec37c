// The RC100 board (Gribbon, Johnston & Bailey 2003): what is instantiated, how it is wired,
// which clock drives what.
//
//   PAL decoder --(write port)--> frame store (2 single-port SRAM banks) --(read port)-->
//   interpolation unit <--(scanlines of coordinates)-- distortion pipeline (scan master)
//   interpolation unit --(scanlines of pixels)--> VGA DAC, or with --output-fifo N:
//   interpolation unit --(scanlines of pixels)--> output FIFO --(scanlines of pixels)--> VGA DAC
//   boot master or firmware CPU --> router --> control registers | LUT block RAM | row-cache block RAM
//   (rv32 image: the RV32 core --> router --> also its code RAM and the CLINT timer;
//    control registers' irq --> MEIP, CLINT --> MTIP/MSIP)
//
// Clocks: the FPGA core clock (default 25.175 MHz, the VGA pixel clock, as on the board)
// drives the SRAM banks, the pipeline and the interpolator; the decoder delivers samples at
// 13.5 MHz.  Without an output FIFO (the paper's design) the DAC is clocked from the core
// clock: the core clock is N times the pixel clock (N = 1 on the board) and the path runs in
// lock-step with the scan; any other core clock is refused.  With a FIFO the DAC runs at
// 25.175 MHz and the FIFO crosses the clock domains.  The RV32 core runs at its
// own clock (default 50 MHz), the CLINT's mtime counts at 1 MHz.
#pragma once

#include <fstream>
#include <memory>
#include <string>

#include "block_ram/block_ram.h"
#include "lensvp_board.h"
#include "lensvp_boot.h"
#include "board/board.h"
#include "board/board_registry.h"
#include "common/tie_off.h"
#include "control_regs/control_regs.h"
#include "diagram/board_diagram.h"
#include "fileio/safe_file.h"
#include "distortion_pipeline/distortion_unit.h"
#include "frame_store/frame_store.h"

#include <optional>
#include "interp_cache/interp_unit.h"
#include "output_fifo/output_fifo.h"
#include "rc100/boot_master.h"
#include "rv32_cpu/clint.h"
#include "rv32_cpu/code_ram.h"
#include "rv32_cpu/elf_image.h"
#include "rv32_cpu/rv32_cpu.h"
#include "test_finisher/test_finisher.h"
#include "uart/console.h"
#include "uart/uart.h"
#include "watchdog/watchdog.h"
#include "rc100/fw_cpu.h"
#include "rc100/keyboard.h"
#include "router/router.h"
#include "vga_dac/vga_dac.h"
#include "tlm_check/bind_checked.h"
#include "video_decoder/video_decoder.h"

namespace lensvp::platform {

struct Rc100Config {
  std::string input;  // "" or "@pattern": built-in test pattern; else image or video file
  int input_ahead = models::kDefaultInputAhead;  // video frames decoded ahead on a worker thread (0: none)
  int frames = 60;    // output frames to simulate
  int channels = 3;   // samples a pixel, decoder to DAC: 3 (BGR) or 1 (grey: the decoder's luma)
  core::CorrectionConfig correction;  // k, centre, normalisation (width/height: 640x480)
  core::InterpVariant interp = core::InterpVariant::cache1;
  double clock_mhz = 25.175;
  int output_fifo = 0;  // pixels between the interpolator and the DAC; 0: none (lock-step)
  models::SwapPolicy swap = models::SwapPolicy::immediate;
  std::optional<models::FrameDram> frame_dram;  // frame_store.kind ddr: the banks in this DRAM
  std::string out_dir;  // PNG per displayed frame when set

  // Boot: false - the BootMaster pokes the registers itself; true - the firmware CPU runs
  // the C firmware (sw/), which boots the hardware and serves its interrupts.
  bool firmware = false;
  double k_step = 0.05;               // firmware: k change per '+' / '-' key press
  std::vector<KeyEvent> keys;         // keyboard input (firmware mode)
  std::string trace_bus;              // firmware: log every bus access here ("-": stderr)
  bool fw_fault_enable_before_lut = false;  // test: firmware enables before loading the LUT
  // Which firmware: "" - the C firmware compiled for the host, on the host CPU model
  // (FirmwareCpu); else an rv32 ELF image the RV32 core boots from its code RAM.
  std::string firmware_image;
  bool fw_boot_block = true;  // image: boot with this configuration (false: the image's own)
  double cpu_mhz = 50.0;      // image: the RV32 core's clock
  int gdb_port = -1;          // image: GDB stub on 127.0.0.1:port (0: any free port); -1 none
  // Firmware tests (RunContext): the console, and what ends the run with a verdict.
  std::string console, console_in;  // image: "" - stdout, prefixed / no input
  models::Rv32Cpu::TrapStop fail_on_trap = models::Rv32Cpu::TrapStop::off;  // image
  bool fail_on_error = false;    // a STATUS.ERR_* bit, or the unit never ran
  bool require_verdict = false;  // image: no PASS/FAIL by the end is a failure
  double fail_on_hang_ms = 0;    // image: the core awake this long ends the run (0: never)
  bool memory_protection = true;  // image: permissions from the ELF's segments, a stack guard
};

// What the firmware did, whichever CPU ran it.
struct FirmwareReport {
  bool booted = false;
  int boot_result = 0;
  sc_core::sc_time boot_done;          // the boot returned (image: the core's first wfi)
  std::uint64_t bus_accesses = 0;      // device accesses (the image's RAM accesses are not bus accesses)
  std::uint64_t boot_accesses = 0;     // of them, during the boot
  std::uint64_t interrupts = 0;        // interrupt handler entries
  lensvp_fw_state state{};             // the firmware's own counters (image: read from its RAM)
  std::optional<lensvp_trap_record> last_trap;  // image: lensvp_last_trap, when it recorded one
};

// The firmware's boot configuration for a board configuration (k, centre, interpolator...).
lensvp_fw_config firmware_config(const Rc100Config& c);

// The board's parameters (its models' declarations, its own defaults and the `lensvp run`
// options that set them), and the configuration resolved parameters describe.
params::ParamTree rc100_params();
Rc100Config rc100_config(const params::ParamSet& p, const RunContext& run);
// --platform rc100 in the registry.
BoardInfo rc100_board_info();

// The STATUS.ERR_* bits set in `status`, by name ("STATUS.ERR_NO_LUT", ...).
std::vector<std::string> status_error_names(std::uint32_t status);

class Rc100 : public sc_core::sc_module, public Board {
 public:
  static constexpr int kWidth = 640, kHeight = 480;
  // The RV32 core's memory map (sw/hal/lensvp_rv32.ld; the devices: lensvp_regs.h).
  static constexpr std::uint32_t kCodeRamBase = LENSVP_RAM_BASE, kCodeRamSize = LENSVP_RAM_SIZE,
                                 kClintBase = LENSVP_CLINT_BASE, kFinisherBase = LENSVP_FINISHER_BASE,
                                 kWatchdogBase = LENSVP_WDT_BASE, kUartBase = LENSVP_UART_BASE;
  static constexpr std::size_t kConsoleInMax = 1 << 20;  // --console-in's size limit
  static constexpr std::uint64_t kStormInterrupts = 1000;  // taken in one hang: called a storm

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
  std::unique_ptr<fileio::OutputFile> trace_file;  // --trace-bus FILE (written whole at finish())
  std::unique_ptr<FirmwareCpu> cpu;  // with the host-compiled firmware
  // With an rv32 image: the image, the core, its code RAM and timer.
  std::unique_ptr<rv32::ElfImage> image;
  std::unique_ptr<models::CodeRam> code_ram;
  std::unique_ptr<models::Clint> clint;
  std::unique_ptr<models::Rv32Cpu> rv32;
  std::unique_ptr<models::TestFinisher> finisher;  // the firmware's verdict
  std::unique_ptr<models::Uart> uart;              // the console
  std::unique_ptr<models::Watchdog> watchdog;
  std::unique_ptr<fileio::OutputFile> console_file;  // --console FILE (written whole at finish)
  std::unique_ptr<models::Console> console;
  std::unique_ptr<Keyboard> keyboard;
  sc_core::sc_signal<bool, sc_core::SC_MANY_WRITERS> irq;  // written from whichever process raises it
  sc_core::sc_signal<bool> mtip, msip;                      // CLINT -> RV32 core
  std::vector<std::unique_ptr<models::TieOff>> tie_offs;  // unused block-RAM ports
  models::TlmCheckers checkers;  // checked build (LENSVP_TLM_CHECK): one per socket binding

  bool has_firmware() const { return cpu || rv32; }
  FirmwareReport firmware_report() const;
  // Which clock drives which module, as wired above (for --diagram); the output FIFO, the
  // bus, the boot master and the keyboard are in none.
  std::vector<ClockDomain> clock_domains() const;

  // Board (rc100_board.cpp).
  sc_core::sc_module& module() override { return *this; }
  sc_core::sc_time quantum() const override { return vga.line_period(); }
  models::Probe<int>& on_frame_done() override { return pipeline.on_frame_done; }
  BoardView view() override;
  void finish() override;
  void report(nlohmann::json& j) const override;
  void summary(std::ostream& os, const nlohmann::json& j) const override;
  void summary_tail(std::ostream& os, const nlohmann::json& j) const override;
  std::optional<RunEnd> run_end() const override;

 protected:
  void start_of_simulation() override;

 private:
  void load_image(const Rc100Config& c, std::ostream* trace);
  // The CPU's activity and the latched k, whichever CPU runs (the views' probes).
  models::Probe<sc_core::sc_time, sc_core::sc_time, bool, std::uint32_t, std::uint32_t> cpu_access_;
  models::Probe<bool, sc_core::sc_time> cpu_state_;
  models::Probe<double> k_latched_;
  // --fail-on-error: the first STATUS.ERR_* bits set, when, and the CPU's last CTRL write.
  struct HwError {
    std::uint32_t bits = 0;
    sc_core::sc_time at;
  };
  std::optional<HwError> hw_error_;
  struct CodeAt {
    std::uint32_t pc = 0, ra = 0;
  };
  std::optional<CodeAt> ctrl_write_at_;  // rv32: the last store to CTRL
  std::optional<CodeAt> finisher_at_;    // rv32: the verdict's store
  struct Expiry {
    CodeAt at;
    std::optional<std::uint32_t> handler;  // the trap handler the core was in
  };
  std::optional<Expiry> watchdog_expiry_;
  void protect_ram();                                  // the rv32 image's memory protection
  std::pair<std::uint32_t, std::uint32_t> guard_{0, 0};  // the stack guard [first, second)
  std::string in_handler(std::optional<std::uint32_t> mcause) const;  // ", in the ... handler" or ", not in a handler"
  // "0x00000123 (main+0x1a)", and ", ra lensvp_drv_enable+0x8" when x1 is in another function.
  std::string where(std::uint32_t pc, std::optional<std::uint32_t> ra = std::nullopt) const;
  std::string where(const CodeAt& c) const { return where(c.pc, c.ra); }
  bool image_booted_ = false;
  sc_core::sc_time image_boot_done_;
  std::uint64_t image_boot_accesses_ = 0;
};

}  // namespace lensvp::platform
