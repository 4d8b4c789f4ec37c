#include "frame_store/dram_banks.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "dram/dram_stats.h"

namespace lensvp::models {

using sc_core::sc_time;

namespace {
constexpr std::uint64_t kPostedTag = ~std::uint64_t(0);      // a posted write: nobody waits for it
constexpr std::uint64_t kBusReadTag = ~std::uint64_t(0) - 1;  // a bus read burst
constexpr std::size_t kMaxPosted = 8192;                      // posted bursts before they are served anyway
}  // namespace

DramBanks::DramBanks(const FrameDram& fd, Clock core_clock, int pixel_bytes)
    : sched_(fd.cfg),
      core_(std::move(core_clock)),
      dram_clock_{"dram.ck", 1e6 / fd.cfg.t.tCK_ps},
      pixel_bytes_(pixel_bytes),
      budget_(fd.read_ahead_ns > 0 ? std::int64_t(std::ceil(fd.read_ahead_ns * 1e3 / fd.cfg.t.tCK_ps))
                                   : fd.cfg.t.tRCD + fd.cfg.t.CL + fd.cfg.t.burst_cycles()) {
  sched_.set_outstanding(kWriter, 0);
  sched_.set_outstanding(kReader, 0);
  sched_.on_done = [this](const dram::BurstDone& d) {
    if (d.burst.tag == kPostedTag) return;
    if (d.burst.tag == kBusReadTag) {
      last_done_ = std::max(last_done_, d.done);
      return;
    }
    if (collecting_) late_ = std::max(late_, d.done - deadline_[std::size_t(d.burst.tag)]);
  };
}

std::int64_t DramBanks::cycle_at(const sc_time& t) const {
  // Times made of whole cycles carry the rounding of the time resolution: 2 ps of tolerance.
  return std::int64_t(std::ceil((t.to_seconds() * 1e12 - 2.0) / config().t.tCK_ps));
}

void DramBanks::submit_posted(std::int64_t up_to) const {
  while (!posted_.empty() && posted_.front().ready <= up_to) {
    sched_.submit(kWriter, posted_.front());
    posted_.pop_front();
  }
}

void DramBanks::drain() const { sched_.drain(); }

const dram::DramStats& DramBanks::stats() const {
  submit_posted(std::numeric_limits<std::int64_t>::max());
  drain();
  return sched_.stats();
}

sc_time DramBanks::write(std::uint64_t addr, std::uint32_t bytes, const sc_time& at) {
  const std::int64_t ready = cycle_at(at);
  requested_write_ += bytes;
  dram::split_axi(addr, bytes, config().c.axi_burst_bytes(), [&](std::uint64_t a, std::uint32_t n) {
    posted_.push_back(dram::Burst{a, n, true, ready, kPostedTag});
  });
  // Behind the reads already served (the reader decided lines ahead of the writer's local
  // time: decoupled, up to a vertical blanking): served now, after them; or no reads for a
  // long while (correction off).
  if (ready <= horizon_ || posted_.size() > kMaxPosted) {
    submit_posted(std::numeric_limits<std::int64_t>::max());
    drain();
  }
  const std::uint64_t accesses = (bytes + config().t.access_bytes() - 1) / config().t.access_bytes();
  return at + dram_clock_.cycles(accesses * std::uint64_t(config().t.burst_cycles()));
}

sc_time DramBanks::read(std::uint64_t addr, std::uint32_t bytes, const sc_time& at) {
  const std::int64_t ready = cycle_at(at);
  requested_read_ += bytes;
  submit_posted(ready);
  last_done_ = ready;
  dram::split_axi(addr, bytes, config().c.axi_burst_bytes(), [&](std::uint64_t a, std::uint32_t n) {
    sched_.submit(kReader, dram::Burst{a, n, false, ready, kBusReadTag});
  });
  drain();
  return dram_clock_.cycles(std::uint64_t(last_done_));
}

sc_time DramBanks::read_line(const std::vector<PixelRead>& reads, const sc_time& start) {
  ++lines_;
  requested_read_ += reads.size() * std::uint64_t(pixel_bytes_);
  if (reads.empty()) return sc_core::SC_ZERO_TIME;
  deadline_.resize(reads.size());
  std::int64_t last = 0;
  for (std::size_t k = 0; k < reads.size(); ++k) {
    const std::int64_t ready = cycle_at(start + core_.cycles(reads[k].clock));
    deadline_[k] = ready + budget_;
    last = std::max(last, ready);
  }
  horizon_ = std::max(horizon_, last);
  submit_posted(last);  // the writer's bursts up to the line's last read go with it, in time order
  for (std::size_t k = 0; k < reads.size(); ++k)
    sched_.submit(kReader, dram::Burst{reads[k].addr, std::uint32_t(pixel_bytes_), false,
                                       deadline_[k] - budget_, std::uint64_t(k)});
  late_ = 0;
  collecting_ = true;
  drain();
  collecting_ = false;
  if (late_ <= 0) return sc_core::SC_ZERO_TIME;
  ++late_lines_;
  const sc_time late = dram_clock_.cycles(std::uint64_t(late_));
  worst_late_ = std::max(worst_late_, late);
  return late;
}

void DramBanks::publish(nlohmann::json& out) const {
  const dram::DramStats& s = stats();
  out = dram::to_json(s, config().t);
  out["preset"] = config().preset;
  out["mapping"] = dram::to_string(config().c.mapping);
  out["policy"] = dram::to_string(config().c.policy);
  out["scheduler"] = dram::to_string(config().c.scheduling);
  out["read_ahead_ns"] = read_ahead().to_seconds() * 1e9;
  // What the accesses cost the data bus: a pixel read moves a whole column access (BL beats).
  const std::int64_t elapsed = s.elapsed_cycles();
  out["access_bytes"] = config().t.access_bytes();
  out["bus_utilisation"] =
      elapsed > 0 ? double((s.reads + s.writes) * std::uint64_t(config().t.burst_cycles())) / double(elapsed) : 0.0;
  out["lines"] = lines_;
  out["late_lines"] = late_lines_;
  out["worst_late_ns"] = worst_late_.to_seconds() * 1e9;
}

}  // namespace lensvp::models
