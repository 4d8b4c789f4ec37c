#include "hd_sink/hd_sink.h"

#include <algorithm>
#include <cstring>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "common/checksum.h"
#include "common/late_pixels.h"

namespace lensvp::models {

namespace {
constexpr const char* kId = "lensvp/hd_sink";
const cv::Vec3b kMagenta(255, 0, 255);  // B, G, R
}  // namespace

HdSink::HdSink(sc_core::sc_module_name name, Hd720Timing timing) : sc_module(name), in("in"), timing_(timing) {
  image_.create(timing_.v_active, timing_.h_active, CV_8UC3);
  image_.setTo(0);
  row_seen_.assign(std::size_t(timing_.v_active), 0);
  in.register_b_transport(this, &HdSink::b_transport);
}

void HdSink::b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time&) {
  ScanlineExt* ext = nullptr;
  gp.get_extension(ext);
  const std::size_t bytes = std::size_t(timing_.h_active) * kChannels;
  if (!ext || !gp.is_write() || gp.get_data_length() != bytes || ext->row < 0 || ext->row >= timing_.v_active) {
    gp.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    return;
  }
  const int y = ext->row;
  current_.frame = ext->frame;
  auto* dst = image_.ptr<cv::Vec3b>(y);
  std::memcpy(image_.ptr<std::uint8_t>(y), gp.get_data_ptr(), bytes);
  row_seen_[std::size_t(y)] = 1;
  sources_.push_back(ext->source_frame);
  if (ext->mixed_source) current_.torn = true;

  // Underruns: pixel x is ready at first_ready + x·interval, shown at pixel_time(f, y, x).
  const LatePixels lp = late_pixels(ext->first_ready, ext->pixel_interval, timing_.pixel_time(ext->frame, y, 0),
                                    timing_.pixel_clock.period(), timing_.h_active);
  if (lp.count) {
    for (int x = lp.first; x < timing_.h_active; ++x)
      if (lp.late(x)) dst[x] = kMagenta;
    current_.underruns += lp.count;
    underruns_ += lp.count;
    if (reports_++ < kMaxReports) {
      std::ostringstream m;
      m << lp.count << " underrun pixel(s) in frame " << ext->frame << " row " << y << " from x=" << lp.first
        << (reports_ == kMaxReports ? " (further underruns counted, not reported)" : "");
      SC_REPORT_WARNING(kId, m.str().c_str());
    }
  }
  gp.set_response_status(tlm::TLM_OK_RESPONSE);
}

void HdSink::end_frame(int f) {
  current_.frame = f;
  for (int y = 0; y < timing_.v_active; ++y)
    if (!row_seen_[std::size_t(y)]) {  // never delivered: the whole row is an underrun
      image_.row(y).setTo(cv::Scalar(kMagenta));
      current_.underruns += std::uint64_t(timing_.h_active);
      underruns_ += std::uint64_t(timing_.h_active);
    }
  // The source: the input frame most rows came from (rows from others make it torn).
  if (!sources_.empty()) {
    std::vector<int> s = sources_;
    std::sort(s.begin(), s.end());
    current_.source_frame = s[s.size() / 2];
    if (s.front() != s.back()) current_.torn = true;
  }
  current_.checksum = fnv1a64(image_.data, image_.total() * image_.elemSize());
  if (!out_dir_.empty()) {
    std::ostringstream name;
    name << out_dir_ << "/frame_" << std::setw(5) << std::setfill('0') << f << ".png";
    if (!cv::imwrite(name.str(), image_)) SC_REPORT_ERROR(kId, ("cannot write " + name.str()).c_str());
  }
  frames_.push_back(current_);
  if (on_frame) on_frame(current_);
  current_ = DisplayedFrame{};
  sources_.clear();
  std::fill(row_seen_.begin(), row_seen_.end(), 0);
}

}  // namespace lensvp::models
