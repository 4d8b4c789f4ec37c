#include "output_fifo/fifo_timing.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "common/on_time.h"
#include "common/pixel_times.h"

namespace lensvp::models {

FifoTiming::FifoTiming(int depth, double write_clock_ps, DisplayRaster raster)
    : depth_(depth), write_sync_ps_(kSyncClocks * write_clock_ps), raster_(raster) {
  if (depth < 1) throw std::invalid_argument("output FIFO depth must be >= 1, not " + std::to_string(depth));
  std::size_t ring = 1;
  while (ring < std::size_t(depth) + 1) ring <<= 1;  // a power of two: indices by mask
  read_at_.assign(ring, 0.0);
}

void FifoTiming::drain_fill_log() {
  if (!fill_log_ || last_p_ < 0) return;
  const std::int64_t mask = std::int64_t(read_at_.size()) - 1;
  for (std::int64_t rd = std::max(read_, first_); rd <= last_p_; ++rd)
    fill_log_->push_back({read_at_[std::size_t(rd & mask)], int(last_p_ - rd)});
  read_ = last_p_ + 1;
}

void FifoTiming::begin_frame() {
  first_ = -1;
  read_ = 0;
  last_p_ = -1;
}

int FifoTiming::fill_after_last_line() const {
  if (last_p_ < 0) return 0;
  const std::int64_t mask = std::int64_t(read_at_.size()) - 1;
  // Pixels before last_p_ + 1 - depth were read before it could go in; read_ lags once full.
  std::int64_t rd = std::max({read_, last_p_ + 1 - depth_, first_});
  while (rd < last_p_ && read_at_[std::size_t(rd & mask)] <= last_write_) ++rd;
  return int(last_p_ + 1 - rd);
}

double FifoTiming::push_line(int row, const double* exit_ps, int n, double* ready_ps) {
  const std::int64_t mask = std::int64_t(read_at_.size()) - 1;
  const double sync_read = empty_latency_ps();
  const double row_shown = raster_.row0_ps + double(row) * raster_.line_ps;
  // Rows arrive in order; a row the producer skipped (abandoned at vsync) ends the frame.
  std::int64_t p = std::int64_t(row) * raster_.width;
  if (first_ < 0) first_ = read_ = p;  // the frame's first pixel: the FIFO is empty before it
  double* read_at = read_at_.data();
  double hold = 0;  // M: the producer's accumulated stall on this line
  std::int64_t rd = std::max(read_, p - depth_);
  int fill = max_fill_;
  int line_min = depth_, line_max = 0;  // (track_line_fill_)
  int x = 0;
  int scalar_until = 0;  // after a pixel held up, the next few one by one (held ones come in runs)
  const bool tracking = track_line_fill_ || fill_log_;
  while (x < n) {
    // Where no pixel is held up, nothing waits on another pixel within `depth` of it and the
    // occupancy is known (the FIFO has been full once): a run of pixels at once, the same
    // arithmetic per pixel as below, up to the end of the ring's slots.
    if (x >= scalar_until && fill >= depth_ && p - depth_ >= first_ && !tracking) {
      const std::int64_t q = (p - depth_) & mask, w = p & mask, ring = mask + 1;
      const int m = int(std::min<std::int64_t>({n - x, depth_, ring - q, ring - w}));
      const int done = pixel_times::time_unheld(read_at + q, exit_ps + x, m, write_sync_ps_, hold, sync_read,
                                                row_shown, raster_.pixel_ps, x, ready_ps + x, read_at + w);
      x += done;
      p += done;
      if (done == m) continue;
      scalar_until = x + kBlock;
    }
    double write = exit_ps[x] + hold;
    if (p - depth_ >= first_) {  // full until pixel p-depth has left
      const double free = read_at[(p - depth_) & mask] + write_sync_ps_;
      if (free > write) {
        hold += free - write;
        write = free;
      }
    }
    const double ready = write + sync_read;
    ready_ps[x] = ready;
    const double shown = row_shown + double(x) * raster_.pixel_ps;
    read_at[p & mask] = shown > ready ? shown : ready;
    // Occupancy when p goes in: written and not yet read (once it has been full, the most it
    // held is known: the depth).
    if (fill < depth_ || tracking) {
      while (rd < p && read_at[rd & mask] <= write) {
        ++rd;
        if (fill_log_) fill_log_->push_back({read_at[(rd - 1) & mask], int(p - rd)});
      }
      const int held = int(p - rd);  // before p goes in
      fill = std::max(fill, held + 1);
      line_min = std::min(line_min, held);
      line_max = std::max(line_max, held + 1);
      if (fill_log_) fill_log_->push_back({write, held + 1});
    }
    ++x;
    ++p;
  }
  read_ = rd;
  max_fill_ = fill;
  if (track_line_fill_) line_fill_min_ = n > 0 ? line_min : 0, line_fill_max_ = line_max;
  if (n > 0) last_p_ = p - 1, last_write_ = ready_ps[n - 1] - sync_read;
  backpressure_ps_ += hold;
  return hold;
}

FifoReplay::FifoReplay(int depth, double write_clock_ps, DisplayRaster raster)
    : fifo_(depth, write_clock_ps, raster), exit_(std::size_t(raster.width)), ready_(std::size_t(raster.width)) {
  fifo_.begin_frame();
}

double FifoReplay::push_row(int row) {
  const DisplayRaster& r = fifo_.raster();
  const double hold = fifo_.push_line(row, exit_.data(), r.width, ready_.data());
  const double shown0 = r.row0_ps + double(row) * r.line_ps;
  for (int x = 0; x < r.width; ++x) late_ += ready_[std::size_t(x)] > shown0 + double(x) * r.pixel_ps + kOnTimeTolerancePs;
  return hold;
}

}  // namespace lensvp::models
