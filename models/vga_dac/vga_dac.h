// VGA DAC: takes one pixel per pixel clock in the active area (VgaTiming).  Scanlines arrive
// as TLM writes (data = width pixels of C bytes, ScanlineExt says when pixel 0 is ready and
// how fast the rest follow).  A pixel not ready by its display time is an underrun: counted,
// reported with where it happened, and shown in magenta.  Completed frames get a checksum
// and, if an output directory is set, are written as PNG.
#pragma once

#include <cstdint>
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>
#include <vector>

#include "common/checksum.h"
#include "common/late_pixels.h"
#include "common/scanline.h"
#include "vga_dac/vga_timing.h"

namespace lensvp::models {

struct DisplayedFrame {
  int frame = 0;
  std::uint64_t checksum = 0;   // fnv1a64 of the frame's bytes (row-major, C bytes a pixel)
  std::uint64_t underruns = 0;  // pixels not ready in time
  int source_frame = -1;        // input frame shown (-1: none decoded yet)
  bool torn = false;            // rows of more than one input frame
};

class VgaDac : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<VgaDac> in;

  VgaDac(sc_core::sc_module_name name, VgaTiming timing, int channels);

  const VgaTiming& timing() const { return timing_; }
  void set_output_dir(const std::string& dir) { out_dir_ = dir; }
  // Called when a frame's last row is in (the platform counts frames, raises vsync).
  std::function<void(const DisplayedFrame&)> on_frame;
  // Ends frame f: rows that never arrived count as underruns.  Called by the scan master.
  void end_frame(int f);

  const std::vector<DisplayedFrame>& frames() const { return frames_; }
  const cv::Mat& last_image() const { return image_; }
  std::uint64_t underruns() const { return underruns_; }

 private:
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);

  VgaTiming timing_;
  int channels_;
  cv::Mat image_;
  std::vector<std::uint8_t> row_seen_;
  DisplayedFrame current_;
  std::vector<int> sources_;
  std::vector<DisplayedFrame> frames_;
  std::uint64_t underruns_ = 0;
  int reports_ = 0;
  std::string out_dir_;
};

}  // namespace lensvp::models
