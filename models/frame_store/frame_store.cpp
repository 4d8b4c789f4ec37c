#include "frame_store/frame_store.h"

#include "common/sideband.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "common/host_prefetch.h"

namespace lensvp::models {

using sc_core::sc_time;

const char* to_string(SwapPolicy p) { return p == SwapPolicy::immediate ? "immediate" : "vsync"; }

SwapPolicy swap_policy_from_string(const std::string& s) {
  if (s == "immediate") return SwapPolicy::immediate;
  if (s == "vsync") return SwapPolicy::vsync;
  throw std::invalid_argument("swap policy '" + s + "' is not one of: immediate, vsync");
}

sc_time SramPort::reserve(int initiator, sc_time start, std::uint64_t cycles, sc_time* waited) {
  const sc_time len = clk_.cycles(cycles);
  sc_time begin = start;
  // Intervals ending before `start` can no longer matter for this or later bookings of
  // the same initiator; keep a short history for the other (up to a quantum behind).
  auto it = std::lower_bound(recent_.begin(), recent_.end(), start,
                             [](const Interval& iv, const sc_time& t) { return iv.end <= t; });
  // Walk the bookings overlapping [begin, begin+len) and push past each.  Waiting behind
  // another initiator is a conflict; behind one's own earlier burst it is just queueing.
  sc_time foreign_wait;
  for (; it != recent_.end() && it->begin < begin + len; ++it)
    if (it->end > begin) {
      if (it->initiator != initiator) foreign_wait += it->end - begin;
      begin = it->end;
    }
  sc_time wait = begin - start;
  if (foreign_wait > sc_core::SC_ZERO_TIME) {
    ++conflicts_;
    conflict_cycles_ += clk_.cycles_in(foreign_wait);
  }
  if (waited) *waited = wait;
  const Interval iv{begin, begin + len, initiator};
  recent_.insert(std::upper_bound(recent_.begin(), recent_.end(), iv,
                                  [](const Interval& a, const Interval& b) { return a.begin < b.begin; }),
                 iv);
  // Prune: nothing that ended more than 64 bookings ago (a few lines) is looked at again.
  if (recent_.size() > 128) recent_.erase(recent_.begin(), recent_.begin() + 64);
  busy_cycles_ += cycles;
  by_[initiator & 1].cycles += cycles;
  ++by_[initiator & 1].bursts;
  if (on_burst) on_burst(Burst{initiator, start, begin, begin + len, foreign_wait});
  return begin + len;
}

FrameStore::FrameStore(sc_core::sc_module_name name, int width, int height, int channels, Clock sram_clock,
                       SwapPolicy policy, std::uint64_t bank_stride, const std::optional<FrameDram>& dram)
    : sc_module(name), write_port("write_port"), read_port("read_port"), input_select("input_select"),
      output_select("output_select"), w_(width), h_(height), c_(channels),
      clk_(sram_clock), stride_(bank_stride), policy_(policy) {
  if (dram) {
    if (2 * bank_stride > dram->cfg.t.capacity())
      throw std::invalid_argument("frame store: two banks of " + std::to_string(bank_stride) + " bytes do not fit the " +
                                  dram->cfg.preset + " DRAM of " + std::to_string(dram->cfg.t.capacity()) + " bytes");
    dram_ = std::make_unique<DramBanks>(*dram, sram_clock, channels);
  }
  if (std::uint64_t(width) * height * channels > bank_stride)
    throw std::invalid_argument("frame store: a " + std::to_string(width) + "x" + std::to_string(height) + "x" +
                                std::to_string(channels) + " frame does not fit a bank of " +
                                std::to_string(bank_stride) + " bytes");
  banks_.reserve(2);  // (a reallocation would copy the first bank's data)
  for (int b = 0; b < 2; ++b) {
    banks_.emplace_back(clk_);
    banks_.back().data.assign(std::size_t(width) * height * channels, 0);
    banks_.back().row_frame.assign(std::size_t(height), -1);
  }
  input_select.register_b_transport(this, &FrameStore::select_transport);
  output_select.register_b_transport(this, &FrameStore::select_transport);
  write_port.register_b_transport(this, &FrameStore::b_transport_write);
  read_port.register_b_transport(this, &FrameStore::b_transport_read);
  read_port.register_get_direct_mem_ptr(this, &FrameStore::get_dmi);
  write_port.register_transport_dbg(this, &FrameStore::transport_dbg);
  read_port.register_transport_dbg(this, &FrameStore::transport_dbg);
}

// Where an address lands: bank and offset, or false past the banks (no narrowing: an
// address at 2^52 is past the banks, not bank 0).
bool FrameStore::locate(std::uint64_t addr, int& bank, std::uint64_t& off) const {
  const std::uint64_t b = addr / stride_;
  off = addr % stride_;
  if (b > 1 || off >= banks_[0].data.size()) return false;
  bank = int(b);
  return true;
}

// Writers and readers go through a bank in order (a line at a time): the next burst's bytes
// asked for from memory now, while the initiator works on these (the host's cache only).
void FrameStore::prefetch_next(const Bank& b, std::uint64_t off, std::uint64_t len) {
  const std::uint64_t ahead = std::min<std::uint64_t>(len, b.data.size() - (off + len));
  prefetch_bytes(b.data.data() + off + len, std::size_t(ahead));
}

void FrameStore::b_transport(int who, tlm::tlm_generic_payload& gp, sc_time& delay) {
  const std::uint64_t len = gp.get_data_length();
  int bank = 0;
  std::uint64_t off = 0;
  if (!locate(gp.get_address(), bank, off) || len > banks_[0].data.size() - off) {
    gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return;
  }
  if (gp.get_byte_enable_ptr()) {  // the SRAM writes whole pixels
    gp.set_response_status(tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
    return;
  }
  // Bursts of whole pixels at consecutive addresses (no streaming: the SRAM address counts).
  if (len == 0 || len % std::uint64_t(c_) || off % std::uint64_t(c_) || gp.get_streaming_width() != len) {
    gp.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
    return;
  }
  if (gp.get_command() == tlm::TLM_IGNORE_COMMAND) {  // no access, no port cycles (booking: reserve())
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
    return;
  }
  Bank& b = banks_[std::size_t(bank)];
  const std::uint64_t pixels = len / std::uint64_t(c_);
  sc_time waited;
  const sc_time now = sc_core::sc_time_stamp();
  const std::uint64_t addr = gp.get_address();
  const sc_time end = !dram_           ? b.port.reserve(who, now + delay, pixels, &waited)  // end >= now + delay
                      : gp.is_write() ? dram_->write(addr, unsigned(len), now + delay)
                                      : dram_->read(addr, unsigned(len), now + delay);
  if (gp.is_write()) {
    if (before_write) before_write(bank);
    std::memcpy(b.data.data() + off, gp.get_data_ptr(), len);
    prefetch_next(b, off, len);
    b.pixels_written += pixels;
    // Rows written carry the input frame being written (tearing is judged from them).
    const int first_row = int(off / (std::uint64_t(w_) * c_));
    const int last_row = int((off + len - 1) / (std::uint64_t(w_) * c_));
    for (int r = first_row; r <= last_row; ++r) b.row_frame[std::size_t(r)] = writing_frame_;
  } else {
    std::memcpy(gp.get_data_ptr(), b.data.data() + off, len);
    prefetch_next(b, off, len);
  }
  delay = end - now;
  gp.set_response_status(tlm::TLM_OK_RESPONSE);
}

bool FrameStore::get_dmi(tlm::tlm_generic_payload& gp, tlm::tlm_dmi& dmi) {
  // Read-only DMI onto one whole bank; the user books its port cycles with reserve().
  int bank = 0;
  std::uint64_t off = 0;
  const std::uint64_t size = banks_[0].data.size();
  if (!locate(gp.get_address(), bank, off)) {
    // Denied: the gap the address is in (after a bank's frame up to the next bank, or past both).
    const std::uint64_t b = gp.get_address() / stride_;
    dmi.set_start_address(b > 1 ? 2 * stride_ : b * stride_ + size);
    dmi.set_end_address(b > 1 ? ~std::uint64_t(0) : b * stride_ + stride_ - 1);
    return false;
  }
  dmi.allow_read();
  dmi.set_dmi_ptr(banks_[std::size_t(bank)].data.data());
  dmi.set_start_address(bank_base(bank));
  dmi.set_end_address(bank_base(bank) + size - 1);
  dmi.set_read_latency(clk_.period());
  return true;
}

// Untimed, no port cycles; clipped at the end of the bank's frame.  Ignore: nothing done.
unsigned FrameStore::transport_dbg(tlm::tlm_generic_payload& gp) {
  int bank = 0;
  std::uint64_t off = 0;
  if (gp.get_command() == tlm::TLM_IGNORE_COMMAND || !locate(gp.get_address(), bank, off)) return 0;
  const unsigned n = unsigned(std::min<std::uint64_t>(gp.get_data_length(), banks_[0].data.size() - off));
  std::uint8_t* mem = banks_[std::size_t(bank)].data.data() + off;
  if (gp.is_write()) {
    if (before_write && n) before_write(bank);
    std::memcpy(mem, gp.get_data_ptr(), n);
  } else {
    std::memcpy(gp.get_data_ptr(), mem, n);
  }
  return n;
}

void FrameStore::begin_input_frame(int id) { writing_frame_ = id; }

void FrameStore::end_input_frame(int id, sc_time t) {
  Bank& done = banks_[std::size_t(write_bank_)];
  done.frame = id;
  done.completed = t;
  if (on_input_frame) on_input_frame(write_bank_, id);
  if (policy_ == SwapPolicy::immediate) {
    std::swap(write_bank_, read_bank_);  // the display reads the new bank from its next line
    ++swaps_;
  } else {
    pending_bank_ = write_bank_;
    write_bank_ = -1;  // nothing free until the display takes the pending bank
  }
}

int FrameStore::begin_output_frame(sc_time) {
  if (policy_ == SwapPolicy::vsync && pending_bank_ >= 0) {
    write_bank_ = read_bank_;
    read_bank_ = pending_bank_;
    pending_bank_ = -1;
    ++swaps_;
  }
  return read_bank_;
}

int FrameStore::bank_for_line(sc_time) { return read_bank_; }

// (Both select sockets take every wire: which socket a wire belongs to is the drawing's, and
// the helpers in bank_select.h use each on its own side.)
void FrameStore::select_transport(tlm::tlm_generic_payload& gp, sc_time&) {
  std::int32_t v = 0;
  switch (gp.get_address()) {
    case kOutputFrame: {
      const int read = begin_output_frame(sc_core::sc_time_stamp());
      sideband_answer(gp, Banks{read, write_bank_});
      return;
    }
    case kLineBank: sideband_answer(gp, std::int32_t(bank_for_line(sc_core::sc_time_stamp()))); return;
    case kFreeBank: sideband_answer(gp, std::int32_t(free_bank())); return;
    case kSwapPolicy:
      if (sideband_value(gp, v)) set_policy(v ? SwapPolicy::vsync : SwapPolicy::immediate);
      return;
    case kInputBegin:
      if (sideband_value(gp, v)) begin_input_frame(v);
      return;
    case kInputEnd:
      if (sideband_value(gp, v)) end_input_frame(v, sc_core::sc_time_stamp());
      return;
    default: gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
  }
}

sc_time FrameStore::read_pixels(int bank, sc_time start, std::vector<DramBanks::PixelRead>& reads) {
  for (auto& r : reads) r.addr += bank_base(bank);
  // The DRAM serves in time order: a reader that runs ahead (decoupled, the priming line a
  // vertical blanking early) waits until its line starts, so that the writer's bursts before
  // then are in the controller first.  (The caller's delay is shortened by the wait.)
  const sc_time now = sc_core::sc_time_stamp();
  const auto kind = sc_core::sc_get_current_process_handle().proc_kind();
  if (start > now && (kind == sc_core::SC_THREAD_PROC_ || kind == sc_core::SC_CTHREAD_PROC_)) sc_core::wait(start - now);
  return dram_->read_line(reads, start);
}

FrameStore::BankStats FrameStore::bank_stats(int bank) const {
  const Bank& b = banks_[std::size_t(bank)];
  return {b.port.busy_cycles(),           b.port.conflicts(),
          b.port.conflict_cycles(),       b.pixels_written,
          b.port.cycles_of(kDecoder),     b.port.cycles_of(kDisplay),
          b.port.bursts_of(kDecoder),     b.port.bursts_of(kDisplay)};
}

void FrameStore::attach_burst_probe(std::function<void(int, const SramPort::Burst&)> probe) {
  const bool first = burst_probe_.empty();
  burst_probe_.attach(std::move(probe));
  if (!first || burst_probe_.empty()) return;
  for (int b = 0; b < 2; ++b)
    banks_[std::size_t(b)].port.on_burst = [this, b](const SramPort::Burst& x) { burst_probe_(b, x); };
}

void FrameStore::declare_params(params::ParamTree& t, const std::string& prefix) {
  t.choice(prefix + ".swap", {"immediate", "vsync"}, "immediate",
           "bank swap policy: at the end of each decoded frame, or held to the display's vsync");
}

void FrameStore::declare_memory_params(params::ParamTree& t, const std::string& prefix) {
  t.choice(prefix + ".kind", {"sram", "ddr"}, "sram",
           "the banks' memory: two single-port SRAMs (the paper's), or one external DRAM (the preset's timing)");
  t.choice(prefix + ".dram.preset", dram::preset_names(), "ddr3-1600-x16",
           "kind ddr: the DRAM (models/dram/README.md: speed bin, width, datasheet)");
  const dram::ControllerConfig c;
  t.choice(prefix + ".dram.mapping", {"preset", "rcb", "rbc", "brc"}, "preset",
           "kind ddr: address bits, high to low (preset: the preset's own, rbc on DDR3, rcb on DDR4/LPDDR4; rcb "
           "row|column|bank, rbc row|bank|column, brc bank|row|column)");
  t.choice(prefix + ".dram.policy", {"open", "closed"}, dram::to_string(c.policy), "kind ddr: page policy");
  t.choice(prefix + ".dram.scheduler", {"fr-fcfs", "in-order"}, dram::to_string(c.scheduling),
           "kind ddr: the controller's scheduler");
  t.integer(prefix + ".dram.queue_depth", 1, 256, c.queue_depth, "accesses",
            "kind ddr: column accesses the scheduler chooses from");
  t.real(prefix + ".dram.read_ahead_ns", 0, 100000, 0, "ns",
         "kind ddr: how far ahead of its need the interpolator issues each read (its read pipeline's depth; 0: one "
         "closed-row read's latency, tRCD + CL + BL/2)");
}

std::optional<FrameDram> FrameStore::memory_from_params(const params::ParamSet& p, const std::string& prefix) {
  if (p.text(prefix + ".kind") == "sram") return std::nullopt;
  const params::ParamView d(p, prefix + ".dram");
  FrameDram fd;
  dram::DramConfig& cfg = fd.cfg;
  cfg = dram::preset(d.text("preset"));
  if (d.text("mapping") != "preset") cfg.c.mapping = dram::mapping_from_string(d.text("mapping"));
  cfg.c.policy = dram::policy_from_string(d.text("policy"));
  cfg.c.scheduling = dram::scheduling_from_string(d.text("scheduler"));
  cfg.c.queue_depth = int(d.integer("queue_depth"));
  fd.read_ahead_ns = d.real("read_ahead_ns");
  dram::check(cfg, prefix + ".dram");
  return fd;
}

void FrameStore::publish(nlohmann::json& out) const {
  out["swaps"] = swaps_;
  out["kind"] = dram_ ? "ddr" : "sram";
  if (dram_) dram_->publish(out["dram"]);
  nlohmann::json banks = nlohmann::json::array();
  for (int b = 0; b < 2; ++b) {
    const BankStats s = bank_stats(b);
    banks.push_back({{"busy_cycles", s.busy_cycles}, {"conflicts", s.conflicts}, {"conflict_cycles", s.conflict_cycles},
                     {"pixels_written", s.pixels_written}, {"write_cycles", s.write_cycles},
                     {"read_cycles", s.read_cycles}, {"write_bursts", s.write_bursts}, {"read_bursts", s.read_bursts}});
  }
  out["banks"] = banks;
}

}  // namespace lensvp::models
