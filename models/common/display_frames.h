// What a display model (the VGA DAC, the 720p sink) does with the scanlines it is given: puts
// each row into the frame being shown, checks its pixels against their display times (late
// ones are underruns: counted, painted magenta, the first few reported with SC_REPORT_WARNING
// under the display's id), and at the end of a frame counts rows that never came, notes the
// input frame shown and whether it tore, checksums it (fnv1a64) and writes it as PNG.
// With the checksum behind (set_checksum_behind), a frame nobody looks at when it ends is
// checksummed on a worker thread (checksum_behind.h) while the next one is assembled in a
// second buffer; frames() has every checksum filled in.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <tlm>
#include <vector>

#include "common/probe.h"
#include "common/checksum_behind.h"
#include "common/late_pixels.h"
#include "common/scanline.h"
#include "common/scanline_target.h"

namespace lensvp::models {

struct DisplayedFrame {
  int frame = 0;
  std::uint64_t checksum = 0;   // fnv1a64 of the frame's bytes (row-major, C bytes a pixel)
  std::uint64_t underruns = 0;  // pixels not ready in time
  int source_frame = -1;        // input frame shown (-1: none decoded yet)
  bool torn = false;            // rows of more than one input frame
};

// One delivered line as the display saw it (run traces: --series, --timeline, --vcd).
struct ShownLine {
  int frame = 0, row = 0, bank = 0, source_frame = -1;
  std::uint64_t late = 0;  // late pixels (underruns) of the line
  int first_late = -1;
  double worst_slack_ps = 0;  // smallest display time less ready time over the line's pixels
  double last_slack_ps = 0;   // the same for its last pixel
  sc_core::sc_time first_ready, last_ready, first_deadline, last_deadline;  // absolute
};

class DisplayFrames {
 public:
  DisplayFrames(int width, int height, int channels, std::string report_id);

  // Row ext.row of frame ext.frame, `data` its width·channels bytes, `late` its late pixels.
  void show_row(const ScanlineExt& ext, const std::uint8_t* data, const LatePixels& late);
  static ShownLine shown_line(const ScanlineExt& ext, const LatePixels& late, const sc_core::sc_time& shown_0,
                              const sc_core::sc_time& shown_last, int width);
  // A scanline transaction on a raster (VgaTiming, Hd720Timing: pixel_time(f, y, x), pixel
  // clock, h_active, v_active): checked (accept_scanline_write; then one row of pixels with a
  // ScanlineExt, else a generic error), its late pixels found, shown.
  template <class Timing>
  void show_scanline(tlm::tlm_generic_payload& gp, const Timing& t) {
    if (!accept_scanline_write(gp)) return;
    ScanlineExt* ext = nullptr;
    gp.get_extension(ext);
    const std::size_t bytes = std::size_t(t.h_active) * std::size_t(image_.channels());
    if (!ext || !gp.is_write() || gp.get_data_length() != bytes || ext->row < 0 || ext->row >= t.v_active) {
      gp.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
      return;
    }
    // Underruns: pixel x is ready at first_ready + x·interval, shown at pixel_time(f, y, x).
    const sc_core::sc_time shown_0 = t.pixel_time(ext->frame, ext->row, 0);
    const double pixel_ps = t.pixel_clock.period_ps();
    const LatePixels late =
        ext->ready_ps ? late_pixels(ext->first_ready, ext->ready_ps, shown_0, pixel_ps, t.h_active)
                      : late_pixels(ext->first_ready, ext->pixel_interval_ps, shown_0, pixel_ps, t.h_active);
    show_row(*ext, gp.get_data_ptr(), late);
    if (on_line) on_line(shown_line(*ext, late, shown_0, t.pixel_time(ext->frame, ext->row, t.h_active - 1), t.h_active));
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
  }
  // Run traces: every line shown (any number of listeners).
  Probe<const ShownLine&> on_line;
  // Run traces: every frame ended (before the display model's on_frame).
  Probe<const DisplayedFrame&, const cv::Mat&> on_frame_shown;
  // Ends frame f: rows that never arrived are underruns; checksum, source, PNG.  Returns it.
  // `checksum_now`: the frame returned carries its checksum (else, with the checksum behind
  // and no on_frame_shown, it is 0 there and filled in frames()).
  const DisplayedFrame& end_frame(int f, bool checksum_now = true);
  // Frames' checksums on a worker thread (the same values, the simulation thread spared them).
  void set_checksum_behind(bool on);

  void set_output_dir(const std::string& dir) { out_dir_ = dir; }
  const std::vector<DisplayedFrame>& frames() const;
  // The frame being shown, or the last one ended if no row of the next has come yet.
  const cv::Mat& last_image() const { return behind_ && sources_.empty() && !shown_.empty() ? shown_ : image_; }
  std::uint64_t underruns() const { return underruns_; }

 private:
  std::string id_;
  cv::Mat image_;
  std::vector<std::uint8_t> row_seen_;
  DisplayedFrame current_;
  std::vector<int> sources_;
  mutable std::vector<DisplayedFrame> frames_;
  // Checksum behind: the worker, frames (index, ticket) whose sums are not yet in frames_, the
  // second buffer (the last frame ended, or the one before: written again only once its sum
  // is done) and its ticket.
  std::unique_ptr<ChecksumBehind> behind_;
  mutable std::vector<std::pair<std::size_t, std::size_t>> pending_;
  cv::Mat spare_, shown_;
  std::size_t spare_ticket_ = 0;
  bool spare_pending_ = false;
  std::uint64_t underruns_ = 0;
  int reports_ = 0;
  std::string out_dir_;
};

}  // namespace lensvp::models
