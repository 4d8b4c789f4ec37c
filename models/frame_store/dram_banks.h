// The frame store's two banks held in one external DRAM (`frame_store.kind = ddr`) instead of
// two single-port SRAMs: the bank contents and roles stay the frame store's, the timing of
// every access comes from the DRAM model's scheduling core (models/dram: JEDEC timing,
// address mapping, open/closed page, FR-FCFS, refresh).  Port 0 is the writer (decoder),
// port 1 the display side (interpolator); the controller's arbiter is between them.
//
//   writes     posted: the controller's write buffer takes a burst at once (the writer never
//              waits; its bursts still take their share of the DRAM, in time order with the
//              reads: they are scheduled together with the first read line after them).  A
//              write older than reads already served (the reader runs ahead of the writer's
//              local time, decoupled, by up to a vertical blanking) is served at once, after
//              them: the DRAM cannot go back in time;
//   a line     the interpolator's frame-buffer reads of one line, each a pixel of C bytes at
//              its bus address, presented when the SRAM design would read it (one read a core
//              clock from the line's start, at each pixel's own clock).  A DRAM design issues
//              its reads ahead of that by its read pipeline's depth (read_ahead: by default one
//              closed-row read's latency, tRCD + CL + BL/2); a read that returns later than its
//              presentation plus that delays the line (refresh, row conflicts, the writer's
//              bursts, a queue full).
//   bus reads  timed in order (tests and tools reading a bank over read_port).
// Times are cycles of the DRAM clock from simulated time 0.  Plain C++ apart from sc_time.
#pragma once

#include <cstdint>
#include <deque>
#include <nlohmann/json_fwd.hpp>
#include <systemc>
#include <vector>

#include "common/clock.h"
#include "dram/dram_config.h"
#include "dram/dram_scheduler.h"

namespace lensvp::models {

// The DRAM of a frame store and how deep its reader's pipeline is.
struct FrameDram {
  dram::DramConfig cfg;
  double read_ahead_ns = 0;  // 0: one closed-row read's latency (tRCD + CL + BL/2)
};

class DramBanks {
 public:
  static constexpr int kWriter = 0, kReader = 1;  // the controller's ports
  // One frame-buffer read of a line: the pixel's bus address and the core clock (from the
  // line's start) at which the SRAM schedule reads it.
  struct PixelRead {
    std::uint64_t addr;
    std::uint64_t clock;
  };

  DramBanks(const FrameDram& dram, Clock core_clock, int pixel_bytes);

  const dram::DramConfig& config() const { return sched_.config(); }
  // A write burst arriving at `at` (posted); returns when its data has crossed the bus at the
  // device's peak rate (the writer's own pace, not the DRAM's state).
  sc_core::sc_time write(std::uint64_t addr, std::uint32_t bytes, const sc_core::sc_time& at);
  // A bus read burst arriving at `at`; returns when its last beat has left the DRAM.
  sc_core::sc_time read(std::uint64_t addr, std::uint32_t bytes, const sc_core::sc_time& at);
  // A line's reads from `start` (in core clocks, `reads` in any order of clock); returns how
  // much later than its budget the latest read returned (zero: the line is on time).
  sc_core::sc_time read_line(const std::vector<PixelRead>& reads, const sc_core::sc_time& start);
  // How far ahead of its need the reader issues a read (its pipeline's depth).
  sc_core::sc_time read_ahead() const { return dram_clock_.cycles(std::uint64_t(budget_)); }

  // The controller's counters (models/dram: bytes, GB/s, efficiency, rows, refresh, latency per
  // port) and the lines': read, late, the worst lateness.  Posted writes are served first.
  void publish(nlohmann::json& out) const;
  std::uint64_t lines() const { return lines_; }
  std::uint64_t late_lines() const { return late_lines_; }
  // Bytes asked of the DRAM so far (the run traces' per-line traffic): counted as the requests
  // arrive, so reading them changes nothing of the schedule (stats() serves what is posted).
  std::uint64_t requested_read_bytes() const { return requested_read_; }
  std::uint64_t requested_write_bytes() const { return requested_write_; }
  const dram::DramStats& stats() const;

 private:
  std::int64_t cycle_at(const sc_core::sc_time& t) const;  // the first DRAM clock edge at or after t
  void submit_posted(std::int64_t up_to) const;             // posted writes presented by `up_to`
  void drain() const;

  mutable dram::Scheduler sched_;
  mutable std::deque<dram::Burst> posted_;
  Clock core_, dram_clock_;
  int pixel_bytes_;
  std::int64_t budget_;  // the read-ahead, DRAM cycles
  std::uint64_t lines_ = 0, late_lines_ = 0, requested_read_ = 0, requested_write_ = 0;
  sc_core::sc_time worst_late_;
  // The line being served: each read's deadline, the latest lateness.
  std::vector<std::int64_t> deadline_;
  mutable std::int64_t late_ = 0, last_done_ = 0;
  std::int64_t horizon_ = 0;  // the latest read presented so far
  mutable bool collecting_ = false;
};

}  // namespace lensvp::models
