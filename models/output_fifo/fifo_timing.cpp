#include "output_fifo/fifo_timing.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "common/on_time.h"

namespace lensvp::models {

FifoTiming::FifoTiming(int depth, double write_clock_ps, DisplayRaster raster)
    : depth_(depth), write_sync_ps_(kSyncClocks * write_clock_ps), raster_(raster) {
  if (depth < 1) throw std::invalid_argument("output FIFO depth must be >= 1, not " + std::to_string(depth));
  std::size_t ring = 1;
  while (ring < std::size_t(depth) + 1) ring <<= 1;  // a power of two: indices by mask
  read_at_.assign(ring, 0.0);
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
  int x = 0;
  while (x < n) {
    // kBlock pixels at once where none of them is held up (nothing waits on another pixel of
    // the block: depth >= kBlock), the occupancy is known (the FIFO has been full once) and
    // their ring slots do not wrap: the same arithmetic per pixel as below, in a loop the
    // compiler vectorises.
    if (fill >= depth_ && depth_ >= kBlock && x + kBlock <= n && p - depth_ >= first_) {
      const std::int64_t q = (p - depth_) & mask, w = p & mask;
      if (q + kBlock <= mask + 1 && w + kBlock <= mask + 1) {
        const double* free_at = read_at + q;
        const double* exit = exit_ps + x;
        const double sync = write_sync_ps_;
        int held = 0;
        for (int j = 0; j < kBlock; ++j) held |= int(free_at[j] + sync > exit[j] + hold);
        if (!held) {
          for (int j = 0; j < kBlock; ++j) {
            const double ready = (exit_ps[x + j] + hold) + sync_read;
            ready_ps[x + j] = ready;
            const double shown = row_shown + double(x + j) * raster_.pixel_ps;
            read_at[w + j] = shown > ready ? shown : ready;
          }
          x += kBlock;
          p += kBlock;
          continue;
        }
      }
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
    if (fill < depth_) {
      while (rd < p && read_at[rd & mask] <= write) ++rd;
      fill = std::max(fill, int(p + 1 - rd));
    }
    ++x;
    ++p;
  }
  read_ = rd;
  max_fill_ = fill;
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
