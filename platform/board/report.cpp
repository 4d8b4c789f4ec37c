#include "board/report.h"

#include <iomanip>
#include <sstream>

namespace lensvp::platform {

nlohmann::json output_fifo_json(const models::DisplayPath& path, const models::OutputFifo* fifo) {
  nlohmann::json j;
  j["depth"] = path.fifo_depth;
  j["coupling"] = path.lockstep() ? "lockstep" : "fifo";
  if (path.lockstep()) {
    j["clocks_per_pixel"] = path.clocks_per_pixel;
    j["max_fill"] = 0;
    j["bram_blocks"] = 0;
    return j;
  }
  j["max_fill"] = fifo->max_fill();
  j["bram_blocks"] = fifo->bram_blocks();
  j["width_bits"] = fifo->width_bits();
  j["bram_aspect"] = std::to_string(fifo->footprint().aspect.depth) + "x" + std::to_string(fifo->footprint().aspect.width);
  j["sync_clocks"] = models::FifoTiming::kSyncClocks;
  j["backpressure_cycles"] = fifo->backpressure_cycles();
  return j;
}

std::string fifo_blocks_phrase(const models::OutputFifo& fifo) {
  const models::BramFootprint& f = fifo.footprint();
  return f.lut_ram_slices > 0 ? "0 (distributed RAM)" : std::to_string(f.blocks);
}

std::string display_path_line(const models::DisplayPath& path, const models::OutputFifo* fifo, double pixel_mhz) {
  std::ostringstream m;
  m << std::fixed << std::setprecision(3);
  if (path.lockstep()) {
    m << "lock-step, no buffer: " << path.clocks_per_pixel << " core clock" << (path.clocks_per_pixel > 1 ? "s" : "")
      << " a pixel, pixel clock " << pixel_mhz << " MHz";
  } else {
    const int slices = fifo->footprint().lut_ram_slices;
    m << "output FIFO " << path.fifo_depth << " pixels (most held " << fifo->max_fill() << ", ";
    if (slices > 0) m << "distributed RAM, " << slices << " slices";
    else m << fifo->bram_blocks() << " block RAM" << (fifo->bram_blocks() == 1 ? "" : "s");
    m << "), pixel clock " << pixel_mhz << " MHz";
  }
  return m.str();
}

double sustainable_fps(double frame_rate, double clock_mhz, double required_mhz, std::uint64_t underruns,
                       double output_fps) {
  double fps = required_mhz > 0 ? std::min(frame_rate, frame_rate * clock_mhz / required_mhz) : frame_rate;
  // Underruns the required clock does not explain (a bank-port conflict with the writer):
  // what was shown without underrun is all that was sustained.
  if (underruns > 0 && fps >= frame_rate) fps = std::min(fps, output_fps);
  return fps;
}

std::string sustainable_phrase(const nlohmann::json& j) {
  const double fps = j["sustainable_fps"].get<double>(), display = j["dac_fps"].get<double>();
  std::ostringstream m;
  m << std::fixed << std::setprecision(2) << "sustainable " << fps << " fps";
  if (fps < display - 0.005)
    m << " (a display that slow; the " << display << " fps one is not held at this clock: its frames underrun)";
  return m.str();
}

void add_input_ahead_stats(nlohmann::json& j, const models::FrameSource& source) {
  j["input_ahead"] = source.is_video() ? source.ahead() : 0;
  j["input_waits"] = source.ahead_waits();
  j["input_wait_s"] = source.ahead_waited_s();
}

}  // namespace lensvp::platform
