// Dual-bank frame store: two banks of single-port synchronous SRAM (RC100, 2003 §3.2.2).
//
// One access per clock per bank.  The decoder writes one bank while the display side reads
// the other; the roles swap per input frame according to a swap policy:
//   immediate  the paper's: roles swap at the end of each decoded frame, the display reads
//              the new bank from its next line on (mid-frame: the output frame tears);
//   vsync      the display takes the new bank at its next vsync; until then neither bank is
//              free, and an input frame that starts meanwhile is dropped (never tears; costs
//              dropped input frames and up to one output frame of latency).
//
// Bus view (both target sockets): bank b at b * bank_stride (kBankStride = 1 MiB unless the
// board says otherwise: a 720p frame needs more), pixel (x, y) of C bytes at
// (y * width + x) * C.  A transaction of n pixels is a burst of n SRAM cycles on that bank's
// port; a burst that finds the port busy waits (counted as a conflict, timed).
// The reading side uses DMI for the data and books its port cycles with reserve().
//
// Kind `ddr` (rc100's `frame_store.kind`): the two banks live in one external DRAM instead
// (frame_store/dram_banks.h): the same contents, roles and bus view, the timing of the DRAM
// model; the reading side then books a line's reads with read_pixels() (their addresses).
#pragma once

#include "common/published.h"

#include "common/probe.h"
#include "common/params.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>
#include <vector>

#include "common/clock.h"
#include "dram/dram_config.h"
#include "frame_store/dram_banks.h"

namespace lensvp::models {

enum class SwapPolicy { immediate, vsync };
const char* to_string(SwapPolicy p);
SwapPolicy swap_policy_from_string(const std::string& s);

// Occupancy of one single-port SRAM: busy intervals in simulated time, so that accesses
// from initiators that run ahead of each other (temporal decoupling) are still arbitrated
// in time order of their start.
class SramPort {
 public:
  explicit SramPort(Clock clk) : clk_(clk) {}
  // Books `cycles` consecutive cycles starting no earlier than `start`; returns the end.
  // If another initiator holds the port then, the burst waits: `waited` gets that time.
  sc_core::sc_time reserve(int initiator, sc_core::sc_time start, std::uint64_t cycles, sc_core::sc_time* waited);

  std::uint64_t busy_cycles() const { return busy_cycles_; }
  std::uint64_t conflicts() const { return conflicts_; }
  std::uint64_t conflict_cycles() const { return conflict_cycles_; }
  // Per initiator (0, 1): SRAM cycles booked and bursts.
  std::uint64_t cycles_of(int initiator) const { return by_[initiator & 1].cycles; }
  std::uint64_t bursts_of(int initiator) const { return by_[initiator & 1].bursts; }

  // One booked burst, for run traces: who, when it was asked for, when it got the port, its
  // length, and the wait behind the other initiator (a conflict when > 0).
  struct Burst {
    int initiator;
    sc_core::sc_time asked, begin, end, foreign_wait;
  };
  // Called for every booking when set (tracing only; unset costs one test a burst).
  std::function<void(const Burst&)> on_burst;

 private:
  struct Interval {
    sc_core::sc_time begin, end;
    int initiator;
  };
  Clock clk_;
  std::vector<Interval> recent_;  // sorted by begin, pruned behind the oldest start seen
  std::uint64_t busy_cycles_ = 0;
  std::uint64_t conflicts_ = 0, conflict_cycles_ = 0;  // bursts that waited for another initiator
  struct PerInitiator {
    std::uint64_t cycles = 0, bursts = 0;
  } by_[2];
};

class FrameStore : public sc_core::sc_module, public Published {
 public:
  // Counters and resources for --stats (`counters.<name>`).
  void publish(nlohmann::json& out) const override;
  // "<prefix>.swap": when the banks swap roles (immediate | vsync).
  static void declare_params(params::ParamTree& t, const std::string& prefix);
  // "<prefix>.kind" (sram | ddr) and the DRAM's "<prefix>.dram.preset", ".mapping", ".policy",
  // ".scheduler", ".queue_depth" (the boards whose store may be a DRAM: rc100).
  static void declare_memory_params(params::ParamTree& t, const std::string& prefix);
  // The DRAM those parameters ask for, or nothing (kind sram).
  static std::optional<FrameDram> memory_from_params(const params::ParamSet& p, const std::string& prefix);
  static constexpr std::uint64_t kBankStride = 0x100000;  // 1 MiB per bank
  enum Initiator { kDecoder = 0, kDisplay = 1 };

  tlm_utils::simple_target_socket<FrameStore> write_port;  // decoder side
  tlm_utils::simple_target_socket<FrameStore> read_port;   // display side

  // The bank multiplexer's control wires (side-band TLM, common/sideband.h; the helpers in
  // frame_store/bank_select.h send them): the writer asks for a bank and marks its frames,
  // the display's scan master takes a bank per frame and per line and sets the swap policy.
  enum Wire : std::uint64_t {
    kOutputFrame = 0x00,  // output_select READ Banks: an output frame starts (vsync): the banks then
    kLineBank = 0x08,     // output_select READ int32: the bank a line starting now reads
    kSwapPolicy = 0x10,   // output_select WRITE int32: 0 immediate, 1 vsync (the latched CTRL.SWAP)
    kFreeBank = 0x20,     // input_select READ int32: the bank a new input frame may go to (-1: none)
    kInputBegin = 0x28,   // input_select WRITE int32 frame: the writer starts input frame `frame`
    kInputEnd = 0x30,     // input_select WRITE int32 frame: ... and has finished it (now)
  };
  struct Banks {
    std::int32_t read_bank, write_bank;  // write_bank -1: none free (vsync policy)
  };
  tlm_utils::simple_target_socket_optional<FrameStore> input_select;   // from the writer (decoder, camera)
  tlm_utils::simple_target_socket_optional<FrameStore> output_select;  // from the display's scan master

  FrameStore(sc_core::sc_module_name name, int width, int height, int channels, Clock sram_clock,
             SwapPolicy policy, std::uint64_t bank_stride = kBankStride,
             const std::optional<FrameDram>& dram = std::nullopt);

  // The banks are in a DRAM (kind ddr): its timing, its counters.
  const DramBanks* dram() const { return dram_.get(); }

  int width() const { return w_; }
  int height() const { return h_; }
  int channels() const { return c_; }
  SwapPolicy policy() const { return policy_; }
  std::uint64_t bank_stride() const { return stride_; }
  std::uint64_t bank_base(int bank) const { return std::uint64_t(bank) * stride_; }
  void set_policy(SwapPolicy p) { policy_ = p; }
  const std::uint8_t* bank_data(int bank) const { return banks_[std::size_t(bank)].data.data(); }

  // Port booking for a DMI user (the interpolator's reads of a line): `cycles` port cycles on
  // `bank` from `start` on, arbitrated with the bus bursts; returns the end, `waited` the wait.
  // This is the only way to book port time (a TLM_IGNORE_COMMAND burst books nothing).
  sc_core::sc_time reserve(int bank, Initiator who, sc_core::sc_time start, std::uint64_t cycles,
                           sc_core::sc_time* waited) {
    return banks_[std::size_t(bank)].port.reserve(who, start, cycles, waited);
  }
  // Kind ddr: a DMI reader's reads of one line (bank offsets of its pixels and the clock of
  // each from `start`); returns how late the DRAM makes the line (DramBanks::read_line).
  // Called from a thread, it first waits until `start` (the DRAM serves in time order).
  sc_core::sc_time read_pixels(int bank, sc_core::sc_time start, std::vector<DramBanks::PixelRead>& reads);

  // Bank roles (the FPGA's bank multiplexer).
  int write_bank() const { return write_bank_; }
  int read_bank() const { return read_bank_; }
  // The bank the decoder may write a new input frame into, or -1 (vsync policy, none free).
  int free_bank() const { return write_bank_; }
  // The decoder starts writing input frame `id`: rows it writes are tagged with it.
  void begin_input_frame(int id);
  // The decoder finished input frame `id` (in the write bank) at time t.
  void end_input_frame(int id, sc_core::sc_time t);
  // The display starts an output frame (vsync) at time t; returns the bank it reads.
  int begin_output_frame(sc_core::sc_time t);
  // The bank the display reads for a line starting at t (immediate swaps apply per line).
  int bank_for_line(sc_core::sc_time t);
  // Input frame id held by each row of a bank (-1: never written) and when it was completed.
  int row_frame(int bank, int row) const { return banks_[std::size_t(bank)].row_frame[std::size_t(row)]; }
  int bank_frame(int bank) const { return banks_[std::size_t(bank)].frame; }
  sc_core::sc_time frame_completed_at(int bank) const { return banks_[std::size_t(bank)].completed; }

  struct BankStats {
    std::uint64_t busy_cycles, conflicts, conflict_cycles, pixels_written;
    std::uint64_t write_cycles, read_cycles, write_bursts, read_bursts;  // by the decoder / the display side
  };
  BankStats bank_stats(int bank) const;
  // Run traces: input frame `id` complete in `bank` (called before the roles swap).
  Probe<int, int> on_input_frame;
  // Run traces: every booked burst on a bank's port (see SramPort::on_burst), any number of
  // listeners; the ports test one empty function a burst until the first is attached.
  void attach_burst_probe(std::function<void(int bank, const SramPort::Burst&)> probe);
  std::uint64_t swaps() const { return swaps_; }
  // Called with the bank before any write into it (a bus burst or a debug write): a DMI reader
  // that still needs values it read from that bank (the interpolator's frame plan) copies them
  // first.  Unset, it costs one test a write.
  std::function<void(int bank)> before_write;

 private:
  Probe<int, const SramPort::Burst&> burst_probe_;
  struct Bank {
    explicit Bank(Clock clk) : port(clk) {}
    std::vector<std::uint8_t> data;
    std::vector<int> row_frame;
    int frame = -1;  // last completed input frame in this bank
    sc_core::sc_time completed;
    SramPort port;
    std::uint64_t pixels_written = 0;
  };

  bool locate(std::uint64_t addr, int& bank, std::uint64_t& off) const;
  static void prefetch_next(const Bank& b, std::uint64_t off, std::uint64_t len);
  void b_transport(int who, tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  void select_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  void b_transport_write(tlm::tlm_generic_payload& gp, sc_core::sc_time& d) { b_transport(kDecoder, gp, d); }
  void b_transport_read(tlm::tlm_generic_payload& gp, sc_core::sc_time& d) { b_transport(kDisplay, gp, d); }
  bool get_dmi(tlm::tlm_generic_payload& gp, tlm::tlm_dmi& dmi);
  unsigned transport_dbg(tlm::tlm_generic_payload& gp);

  int w_, h_, c_;
  Clock clk_;
  std::uint64_t stride_;
  SwapPolicy policy_;
  std::vector<Bank> banks_;
  int write_bank_ = 0, read_bank_ = 1;
  int pending_bank_ = -1;  // vsync policy: completed bank waiting for the display
  std::uint64_t swaps_ = 0;
  int writing_frame_ = -1;
  std::unique_ptr<DramBanks> dram_;  // kind ddr
};

}  // namespace lensvp::models
