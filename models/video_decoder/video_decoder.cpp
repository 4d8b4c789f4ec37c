#include "video_decoder/video_decoder.h"

#include <nlohmann/json.hpp>

#include <sstream>
#include <stdexcept>

#include "common/luma.h"
#include "control_regs/control_regs.h"
#include "frame_store/frame_writer.h"

namespace lensvp::models {

using sc_core::sc_time;

VideoDecoder::VideoDecoder(sc_core::sc_module_name name, std::shared_ptr<FrameSource> source, const FrameStore& store,
                           PalTiming timing)
    : sc_module(name), out("out"), select("select"), frame_done("frame_done"), source_(std::move(source)),
      store_(store), timing_(timing) {
  if (store.channels() != 1 && store.channels() != 3)
    throw std::invalid_argument("video decoder: a frame store of " + std::to_string(store.channels()) +
                                " samples a pixel; allowed 1 (grey: the luma) or 3 (BGR)");
  SC_HAS_PROCESS(VideoDecoder);
  SC_THREAD(capture);
}

void VideoDecoder::capture() {
  const int w = store_.width(), h = store_.height(), c = store_.channels();
  const cv::Rect win = capture_window(w, h);
  // Rows in the order the fields deliver them: even rows (field 1), then odd rows (field 2).
  std::vector<int> order;
  for (int field = 0; field < 2; ++field)
    for (int r = win.y + ((win.y + field) % 2 ? 1 : 0); r < win.y + win.height; r += 2) order.push_back(r);
  // The captured segment of a line has fully arrived this long after the line starts.
  const sc_time segment_done = timing_.sample_clock.cycles(std::uint64_t(timing_.active_offset_samples + win.x + w));

  std::vector<std::uint8_t> line(std::size_t(w) * std::size_t(c));
  for (int n = 0;; ++n) {
    const sc_time frame_t0 = timing_.frame_period() * double(n);
    auto time_of = [&](int active_row) {
      return frame_t0 + timing_.line_period() * double(timing_.line_of_row(active_row)) + segment_done;
    };
    cv::Mat pal;
    const auto row = [&](int i) {
      if (pal.empty()) pal = source_->pal_frame(n);  // (only once the frame has a bank)
      const int r = order[std::size_t(i)];
      const std::uint8_t* bgr = pal.ptr<std::uint8_t>(r) + std::size_t(win.x) * 3;
      if (c == 3) {
        std::memcpy(line.data(), bgr, line.size());
      } else {  // a grey board keeps the decoder's luma (BT.601 weights, common/luma.h)
        for (int x = 0; x < w; ++x) line[std::size_t(x)] = bt601_luma(bgr[3 * x], bgr[3 * x + 1], bgr[3 * x + 2]);
      }
      return ArrivedRow{r - win.y, line.data(), time_of(r)};
    };
    const std::optional<sc_time> done = write_frame(out, select, qk_, n, time_of(order.front()), int(order.size()),
                                                    line.size(), store_.bank_stride(), row, "lensvp/video_decoder");
    if (!done) {
      ++frames_dropped_;
      tell_registers(ControlRegs::kInDropped, n, "a dropped input frame");
      qk_.set(frame_t0 + timing_.frame_period() - sc_core::sc_time_stamp());
      qk_.sync();
      continue;
    }
    ++frames_written_;
    tell_registers(ControlRegs::kInFrame, n, "an input frame's end");
    on_frame_end(n, *done);
  }
}

// The frame_done wire (when bound): a refusal is a wiring error either way.
void VideoDecoder::tell_registers(std::uint64_t wire, int frame, const char* what) {
  if (frame_done.size() && !sideband_write(frame_done, wire, std::int32_t(frame)))
    SC_REPORT_ERROR("lensvp/video_decoder", (std::string("the registers refused ") + what).c_str());
}

void VideoDecoder::publish(nlohmann::json& out) const {
  out["frames_written"] = frames_written_;
  out["frames_dropped"] = frames_dropped_;
}

}  // namespace lensvp::models
