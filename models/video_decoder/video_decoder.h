// PAL video decoder (the RC100's decoder chip and the FPGA's capture logic): 50 interlaced
// fields a second at the BT.601 rate (13.5 MHz, 864 x 625 total, 720 x 576 active).
// Field 1 carries the even active rows (PAL lines 23..310), field 2 the odd rows (lines
// 335..622); weaving the two fields deinterlaces the frame.  The capture window (the
// centre width x height of the active area) is written row by row into the frame store's
// current write bank: each row goes as one burst when its last captured sample has arrived
// (a line FIFO), at the time the PAL timing gives.  End of frame is signalled after the
// window's last row.  With the vsync swap policy a frame that finds no free bank is dropped.
#pragma once

#include "common/published.h"

#include <functional>
#include <memory>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/tlm_quantumkeeper.h>

#include "common/clock.h"
#include "common/probe.h"
#include "frame_store/frame_store.h"
#include "video_decoder/frame_source.h"

namespace lensvp::models {

struct PalTiming {
  Clock sample_clock{"pal_sample", 13.5};
  int samples_per_line = 864, lines_per_frame = 625;
  int active_offset_samples = 144;  // sync + back porch before the first active sample
  int field1_first_line = 23, field2_first_line = 335;

  sc_core::sc_time line_period() const { return sample_clock.cycles(std::uint64_t(samples_per_line)); }
  sc_core::sc_time frame_period() const { return line_period() * double(lines_per_frame); }
  double frame_rate() const { return sample_clock.mhz * 1e6 / (double(samples_per_line) * lines_per_frame); }
  // PAL line (0-based in the frame) carrying active row r.
  int line_of_row(int r) const { return (r % 2 == 0 ? field1_first_line : field2_first_line) + r / 2; }
};

class VideoDecoder : public sc_core::sc_module, public Published {
 public:
  // Counters and resources for --stats (`counters.<name>`).
  void publish(nlohmann::json& out) const override;
  tlm_utils::simple_initiator_socket<VideoDecoder> out;     // to the frame store's write port
  tlm_utils::simple_initiator_socket<VideoDecoder> select;  // to the frame store's input_select (bank roles)
  // To the registers' decoder_in (optional): each input frame complete (IN_FRAMES, its
  // interrupt) or dropped (DROPPED_FRAMES).
  tlm_utils::simple_initiator_socket_optional<VideoDecoder> frame_done;

  // `store`: the frame store's geometry (width, height, channels, bank stride); the decoder
  // reaches the store itself only through `out` and `select`.
  VideoDecoder(sc_core::sc_module_name name, std::shared_ptr<FrameSource> source, const FrameStore& store,
               PalTiming timing = {});

  Probe<int, sc_core::sc_time> on_frame_end;  // run traces, tests: input frame n complete at t

  int frames_written() const { return frames_written_; }
  int frames_dropped() const { return frames_dropped_; }
  const PalTiming& timing() const { return timing_; }
  const FrameSource& source() const { return *source_; }

 private:
  void tell_registers(std::uint64_t wire, int frame, const char* what);
  void capture();

  std::shared_ptr<FrameSource> source_;
  const FrameStore& store_;
  PalTiming timing_;
  tlm_utils::tlm_quantumkeeper qk_;
  int frames_written_ = 0, frames_dropped_ = 0;
};

}  // namespace lensvp::models
