// External DRAM: the device's JEDEC timing and the controller's settings (plain C++, no
// SystemC).  Every timing is a whole number of cycles of the DRAM clock (tCK, the command
// clock: data moves on both edges) except tCK itself; presets are speed bins of public
// datasheets (models/dram/README.md says which).  declare_params() declares every field as a
// parameter under a prefix ("dram.tRCD", "dram.policy", ...) with the preset's value as its
// default; read_params() reads them back and checks what one field cannot check alone.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/params.h"

namespace lensvp::dram {

// JEDEC device timing and geometry.  Cycle counts are nCK (cycles of tCK).
struct DeviceTiming {
  double tCK_ps = 0;  // command clock period; the data rate is 2 / tCK
  int CL = 0;         // read latency: RD command to first data
  int CWL = 0;        // write latency: WR command to first data
  int tRCD = 0;       // ACT to RD/WR, same bank
  int tRP = 0;        // PRE to ACT, same bank
  int tRAS = 0;       // ACT to PRE, same bank
  int tRC = 0;        // ACT to ACT, same bank
  int tRRD_S = 0;     // ACT to ACT, other bank group (same rank)
  int tRRD_L = 0;     // ACT to ACT, same bank group
  int tFAW = 0;       // window holding at most four ACTs (same rank)
  int tCCD_S = 0;     // RD/WR to RD/WR, other bank group
  int tCCD_L = 0;     // RD/WR to RD/WR, same bank group
  int tWR = 0;        // end of write data to PRE, same bank
  int tWTR_S = 0;     // end of write data to RD, other bank group (same rank)
  int tWTR_L = 0;     // end of write data to RD, same bank group
  int tRTP = 0;       // RD to PRE, same bank
  int tRFC = 0;       // REF to next ACT (all banks)
  int tREFI = 0;      // average refresh interval
  int tRTRS = 0;      // data-bus gap between bursts of two ranks
  int BL = 0;         // burst length, beats of one column access
  int banks = 0;      // banks per rank (all bank groups)
  int bank_groups = 0;
  int ranks = 0;
  int rows = 0;       // rows per bank
  int columns = 0;    // columns per row (one column = one beat of the whole bus)
  int width_bits = 0; // data bus width

  int burst_cycles() const { return BL / 2; }                        // data cycles of one access
  std::uint32_t access_bytes() const { return std::uint32_t(BL) * std::uint32_t(width_bits) / 8; }
  std::uint32_t page_bytes() const { return std::uint32_t(columns) * std::uint32_t(width_bits) / 8; }
  std::uint64_t capacity() const {
    return std::uint64_t(ranks) * std::uint64_t(banks) * std::uint64_t(rows) * page_bytes();
  }
  double data_rate_mtps() const { return 2e6 / tCK_ps; }                   // transfers per µs
  double peak_gbps() const { return data_rate_mtps() * width_bits / 8 / 1e3; }  // GB/s (1e9 bytes)
  double ns(double cycles) const { return cycles * tCK_ps / 1e3; }
};

enum class Mapping { rbc, rcb, brc };
enum class PagePolicy { open, closed };
enum class Scheduling { fr_fcfs, in_order };
enum class Arbitration { round_robin, fixed };

// The controller: address mapping, page policy, scheduler, queue, ports' arbiter, AXI bursts.
struct ControllerConfig {
  Mapping mapping = Mapping::rcb;
  PagePolicy policy = PagePolicy::open;
  Scheduling scheduling = Scheduling::fr_fcfs;
  Arbitration arbitration = Arbitration::round_robin;
  int queue_depth = 32;       // column accesses the scheduler chooses from
  int hit_cap = 16;           // FR-FCFS: requests served ahead of the oldest before it is served
  int rw_batch = 32;          // FR-FCFS: column accesses in one direction while the other waits
  int axi_beat_bytes = 64;    // a port's AXI data width (presets: one column access, BL x width/8)
  int axi_burst_len = 16;     // beats of the longest AXI burst (INCR, 1..256)
  bool gather = true;         // TLM: b_transport waits a delta so that same-instant calls are arbitrated together

  std::uint32_t axi_burst_bytes() const { return std::uint32_t(axi_beat_bytes) * std::uint32_t(axi_burst_len); }
};

struct DramConfig {
  std::string preset;  // the preset the defaults came from
  DeviceTiming t;
  ControllerConfig c;
};

const char* to_string(Mapping m);
const char* to_string(PagePolicy p);
const char* to_string(Scheduling s);
const char* to_string(Arbitration a);
// The inverse of to_string, for a name the parameter layer has checked (else std::logic_error).
Mapping mapping_from_string(const std::string& name);
PagePolicy policy_from_string(const std::string& name);
Scheduling scheduling_from_string(const std::string& name);
Arbitration arbitration_from_string(const std::string& name);

// The presets' names, in the order they are listed.
const std::vector<std::string>& preset_names();
// A preset (its controller settings at their defaults); an unknown name throws
// params::ParamError naming the presets.
DramConfig preset(const std::string& name);

// Declares every field under `prefix` ("dram" -> "dram.tCK_ps", "dram.CL", ..., "dram.policy")
// with the preset's values as defaults.  An unknown preset throws params::ParamError.
void declare_params(params::ParamTree& tree, const std::string& prefix, const std::string& preset_name);
// Reads the fields back; a combination no device has (bank groups that do not divide the
// banks, an access wider than a row, CWL above CL, ...) throws params::ParamError naming the
// parameters.
DramConfig read_params(const params::ParamView& view, const std::string& preset_name);
// The same checks on a configuration built in code.
void check(const DramConfig& cfg, const std::string& prefix = "dram");

}  // namespace lensvp::dram
