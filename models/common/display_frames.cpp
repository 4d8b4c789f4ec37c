#include "common/display_frames.h"
#include "common/report_limit.h"

#include <algorithm>
#include <cstring>
#include <iomanip>
#include <sstream>
#include <systemc>

#include "common/checksum.h"
#include "common/clock.h"
#include "common/host_prefetch.h"
#include "media/media.h"

namespace lensvp::models {

DisplayFrames::DisplayFrames(int width, int height, int channels, std::string report_id) : id_(std::move(report_id)) {
  image_.create(height, width, CV_8UC(channels));
  image_.setTo(0);
  row_seen_.assign(std::size_t(height), 0);
}

namespace {
// Magenta in BGR; 255 on a grey display.
cv::Scalar magenta(int channels) { return channels == 3 ? cv::Scalar(255, 0, 255) : cv::Scalar(255); }
}  // namespace

void DisplayFrames::show_row(const ScanlineExt& ext, const std::uint8_t* data, const LatePixels& late) {
  const int y = ext.row, w = image_.cols, c = image_.channels();
  current_.frame = ext.frame;
  std::uint8_t* dst = image_.ptr<std::uint8_t>(y);
  std::memcpy(dst, data, std::size_t(w) * std::size_t(c));
  if (y + 1 < image_.rows)  // rows come in order
    prefetch_bytes(image_.ptr<std::uint8_t>(y + 1), std::size_t(w) * std::size_t(c));
  row_seen_[std::size_t(y)] = 1;
  sources_.push_back(ext.source_frame);
  if (ext.mixed_source) current_.torn = true;
  if (!late.count) return;
  for (int x = late.first; x < w; ++x)
    if (late.late(x))
      for (int k = 0; k < c; ++k) dst[x * c + k] = c == 3 ? (k == 1 ? 0 : 255) : 255;
  current_.underruns += late.count;
  underruns_ += late.count;
  if (reports_++ < max_reports_of_a_kind()) {
    std::ostringstream m;
    m << late.count << " underrun pixel(s) in frame " << ext.frame << " row " << y << " from x=" << late.first
      << (reports_ == max_reports_of_a_kind() ? " (further underruns counted, not reported)" : "");
    SC_REPORT_WARNING(id_.c_str(), m.str().c_str());
  }
}

ShownLine DisplayFrames::shown_line(const ScanlineExt& ext, const LatePixels& late, const sc_core::sc_time& shown_0,
                                    const sc_core::sc_time& shown_last, int width) {
  ShownLine l;
  l.frame = ext.frame;
  l.row = ext.row;
  l.bank = ext.bank;
  l.source_frame = ext.source_frame;
  l.late = late.count;
  l.first_late = late.first;
  l.worst_slack_ps = late.worst_slack(width);
  l.last_slack_ps = late.slack(width - 1);
  l.first_ready = ext.first_ready;
  const double last_ps = ext.ready_ps ? ext.ready_ps[width - 1] : ext.pixel_interval_ps * (width - 1);
  l.last_ready = ext.first_ready + from_ps(last_ps);
  l.first_deadline = shown_0;
  l.last_deadline = shown_last;
  return l;
}

void DisplayFrames::set_checksum_behind(bool on) {
  if (on == bool(behind_)) return;
  if (!on) {
    frames();  // the sums still on the worker
    spare_pending_ = false;
    spare_.release();
    shown_.release();
    behind_.reset();
    return;
  }
  behind_ = std::make_unique<ChecksumBehind>();
}

const std::vector<DisplayedFrame>& DisplayFrames::frames() const {
  for (const auto& [i, ticket] : pending_) frames_[i].checksum = behind_->result(ticket);
  pending_.clear();
  return frames_;
}

const DisplayedFrame& DisplayFrames::end_frame(int f, bool checksum_now) {
  current_.frame = f;
  for (int y = 0; y < image_.rows; ++y)
    if (!row_seen_[std::size_t(y)]) {  // never delivered: the whole row is an underrun
      image_.row(y).setTo(magenta(image_.channels()));
      current_.underruns += std::uint64_t(image_.cols);
      underruns_ += std::uint64_t(image_.cols);
    }
  // The source: the input frame most rows came from (rows from others make it torn).
  if (!sources_.empty()) {
    std::vector<int> s = sources_;
    std::sort(s.begin(), s.end());
    current_.source_frame = s[s.size() / 2];
    if (s.front() != s.back()) current_.torn = true;
  }
  const bool behind = behind_ && !checksum_now && !on_frame_shown && image_.isContinuous();
  std::size_t ticket = 0;
  if (behind) {
    ticket = behind_->add(image_);
    pending_.emplace_back(frames_.size(), ticket);
  } else {
    current_.checksum = fnv1a64(image_.data, image_.total() * image_.elemSize());
  }
  if (!out_dir_.empty()) {
    std::ostringstream name;
    name << out_dir_ << "/frame_" << std::setw(5) << std::setfill('0') << f << ".png";
    try {
      if (!media::imwrite(name.str(), image_)) SC_REPORT_ERROR(id_.c_str(), ("cannot write " + name.str()).c_str());
    } catch (const std::runtime_error& e) {  // a failed write: nothing of the file is left
      SC_REPORT_ERROR(id_.c_str(), e.what());
    }
  }
  frames_.push_back(current_);
  if (on_frame_shown) on_frame_shown(frames_.back(), image_);
  if (behind) {
    // The next frame goes into the other buffer: each of its bytes is written anew (a row
    // delivered, or magenta), so what that buffer held does not matter once its sum is done.
    if (spare_.empty()) spare_.create(image_.size(), image_.type());
    else if (spare_pending_) behind_->result(spare_ticket_);
    shown_ = image_;
    std::swap(image_, spare_);
    spare_ticket_ = ticket;
    spare_pending_ = true;
  }
  current_ = DisplayedFrame{};
  sources_.clear();
  std::fill(row_seen_.begin(), row_seen_.end(), 0);
  return frames_.back();
}

}  // namespace lensvp::models
