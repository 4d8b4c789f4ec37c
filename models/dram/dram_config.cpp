#include "dram/dram_config.h"

#include <map>

namespace lensvp::dram {

namespace {

// One integer field of the device: its parameter name, member, range (or the values a
// device can have) and description.
struct IntField {
  const char* name;
  int DeviceTiming::*member;
  long long lo, hi;
  std::vector<int> choices;  // empty: any value in lo..hi
  const char* unit;
  const char* description;
};

const std::vector<IntField>& int_fields() {
  static const std::vector<IntField> fields = {
      {"CL", &DeviceTiming::CL, 1, 128, {}, "tCK", "read latency: RD command to first data"},
      {"CWL", &DeviceTiming::CWL, 1, 128, {}, "tCK", "write latency: WR command to first data"},
      {"tRCD", &DeviceTiming::tRCD, 1, 256, {}, "tCK", "ACT to RD/WR in the same bank"},
      {"tRP", &DeviceTiming::tRP, 1, 256, {}, "tCK", "PRE to ACT in the same bank"},
      {"tRAS", &DeviceTiming::tRAS, 1, 512, {}, "tCK", "ACT to PRE in the same bank"},
      {"tRC", &DeviceTiming::tRC, 1, 1024, {}, "tCK", "ACT to ACT in the same bank"},
      {"tRRD_S", &DeviceTiming::tRRD_S, 1, 256, {}, "tCK", "ACT to ACT in another bank group of the rank"},
      {"tRRD_L", &DeviceTiming::tRRD_L, 1, 256, {}, "tCK", "ACT to ACT in the same bank group"},
      {"tFAW", &DeviceTiming::tFAW, 1, 1024, {}, "tCK", "window in which a rank takes at most four ACTs"},
      {"tCCD_S", &DeviceTiming::tCCD_S, 1, 64, {}, "tCK", "RD/WR to RD/WR in another bank group"},
      {"tCCD_L", &DeviceTiming::tCCD_L, 1, 64, {}, "tCK", "RD/WR to RD/WR in the same bank group"},
      {"tWR", &DeviceTiming::tWR, 1, 256, {}, "tCK", "end of write data to PRE in the same bank"},
      {"tWTR_S", &DeviceTiming::tWTR_S, 1, 64, {}, "tCK", "end of write data to RD in another bank group"},
      {"tWTR_L", &DeviceTiming::tWTR_L, 1, 64, {}, "tCK", "end of write data to RD in the same bank group"},
      {"tRTP", &DeviceTiming::tRTP, 1, 64, {}, "tCK", "RD to PRE in the same bank"},
      {"tRFC", &DeviceTiming::tRFC, 1, 8192, {}, "tCK", "all-bank REF to the next ACT"},
      {"tREFI", &DeviceTiming::tREFI, 16, 1000000, {}, "tCK", "refresh interval (one all-bank REF each)"},
      {"tRTRS", &DeviceTiming::tRTRS, 0, 16, {}, "tCK", "data-bus gap between bursts of two ranks"},
      {"BL", &DeviceTiming::BL, 0, 0, {4, 8, 16}, "beats", "burst length of one column access"},
      {"banks", &DeviceTiming::banks, 0, 0, {4, 8, 16, 32}, "", "banks per rank, all bank groups together"},
      {"bank_groups", &DeviceTiming::bank_groups, 0, 0, {1, 2, 4, 8}, "", "bank groups per rank (1: none)"},
      {"ranks", &DeviceTiming::ranks, 0, 0, {1, 2, 4}, "", "ranks sharing the bus"},
      {"rows", &DeviceTiming::rows, 0, 0, {1024, 2048, 4096, 8192, 16384, 32768, 65536, 131072, 262144}, "",
       "rows per bank"},
      {"columns", &DeviceTiming::columns, 0, 0, {256, 512, 1024, 2048, 4096}, "",
       "columns per row (a column: one beat of the bus)"},
      {"width_bits", &DeviceTiming::width_bits, 0, 0, {8, 16, 32, 64, 128}, "bits", "data bus width"},
  };
  return fields;
}

// The presets.  Nanosecond datasheet figures -> nCK (ceil; tREFI, a maximum, floor): the
// README's preset table gives each figure in ns beside these.
DeviceTiming ddr3_1600_x16() {
  DeviceTiming t;
  t.tCK_ps = 1250;  // DDR3-1600K 11-11-11, 4 Gb x16 (2 KB page)
  t.CL = 11, t.CWL = 8, t.tRCD = 11, t.tRP = 11, t.tRAS = 28, t.tRC = 39;
  t.tRRD_S = t.tRRD_L = 6, t.tFAW = 32, t.tCCD_S = t.tCCD_L = 4;
  t.tWR = 12, t.tWTR_S = t.tWTR_L = 6, t.tRTP = 6, t.tRFC = 208, t.tREFI = 6240, t.tRTRS = 2;
  t.BL = 8, t.banks = 8, t.bank_groups = 1, t.ranks = 1, t.rows = 32768, t.columns = 1024, t.width_bits = 16;
  return t;
}

DeviceTiming ddr4_2400_x64() {
  DeviceTiming t;
  t.tCK_ps = 833.333;  // DDR4-2400R 16-16-16, 8 Gb x8 devices (1 KB page), 8 of them: a 64-bit rank
  t.CL = 16, t.CWL = 12, t.tRCD = 16, t.tRP = 16, t.tRAS = 39, t.tRC = 55;
  t.tRRD_S = 4, t.tRRD_L = 6, t.tFAW = 26, t.tCCD_S = 4, t.tCCD_L = 6;
  t.tWR = 18, t.tWTR_S = 3, t.tWTR_L = 9, t.tRTP = 9, t.tRFC = 420, t.tREFI = 9360, t.tRTRS = 2;
  t.BL = 8, t.banks = 16, t.bank_groups = 4, t.ranks = 1, t.rows = 65536, t.columns = 1024, t.width_bits = 64;
  return t;
}

DeviceTiming ddr4_3200_x64() {
  DeviceTiming t;
  t.tCK_ps = 625;  // DDR4-3200AA 22-22-22, 8 Gb x8 devices (1 KB page), a 64-bit rank
  t.CL = 22, t.CWL = 16, t.tRCD = 22, t.tRP = 22, t.tRAS = 52, t.tRC = 74;
  t.tRRD_S = 4, t.tRRD_L = 8, t.tFAW = 34, t.tCCD_S = 4, t.tCCD_L = 8;
  t.tWR = 24, t.tWTR_S = 4, t.tWTR_L = 12, t.tRTP = 12, t.tRFC = 560, t.tREFI = 12480, t.tRTRS = 2;
  t.BL = 8, t.banks = 16, t.bank_groups = 4, t.ranks = 1, t.rows = 65536, t.columns = 1024, t.width_bits = 64;
  return t;
}

DeviceTiming lpddr4_4266_x32() {
  DeviceTiming t;
  t.tCK_ps = 468.75;  // LPDDR4-4266, 8 Gb a channel, two x16 channels in lock-step as one x32 bus
  t.CL = 36, t.CWL = 18, t.tRCD = 39, t.tRP = 39, t.tRAS = 90, t.tRC = 129;
  t.tRRD_S = t.tRRD_L = 22, t.tFAW = 86, t.tCCD_S = t.tCCD_L = 8;
  t.tWR = 39, t.tWTR_S = t.tWTR_L = 22, t.tRTP = 16, t.tRFC = 598, t.tREFI = 8328, t.tRTRS = 2;
  t.BL = 16, t.banks = 8, t.bank_groups = 1, t.ranks = 1, t.rows = 65536, t.columns = 1024, t.width_bits = 32;
  return t;
}

const std::map<std::string, DeviceTiming (*)()>& presets() {
  static const std::map<std::string, DeviceTiming (*)()> p = {{"ddr3-1600-x16", ddr3_1600_x16},
                                                             {"ddr4-2400-x64", ddr4_2400_x64},
                                                             {"ddr4-3200-x64", ddr4_3200_x64},
                                                             {"lpddr4-4266-x32", lpddr4_4266_x32}};
  return p;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " | ") + x;
  return s;
}

template <class E>
E parse_enum(const std::string& text, std::initializer_list<E> all) {
  for (E e : all)
    if (text == to_string(e)) return e;
  throw std::logic_error("no such value " + text);  // the parameter layer has checked it
}

bool power_of_two(std::uint64_t v) { return v && !(v & (v - 1)); }

}  // namespace

const char* to_string(Mapping m) {
  switch (m) {
    case Mapping::rbc: return "rbc";
    case Mapping::rcb: return "rcb";
    case Mapping::brc: return "brc";
  }
  return "?";
}
const char* to_string(PagePolicy p) { return p == PagePolicy::open ? "open" : "closed"; }
const char* to_string(Scheduling s) { return s == Scheduling::fr_fcfs ? "fr-fcfs" : "in-order"; }
const char* to_string(Arbitration a) { return a == Arbitration::round_robin ? "round-robin" : "fixed"; }
Mapping mapping_from_string(const std::string& name) { return parse_enum(name, {Mapping::rbc, Mapping::rcb, Mapping::brc}); }
PagePolicy policy_from_string(const std::string& name) { return parse_enum(name, {PagePolicy::open, PagePolicy::closed}); }
Scheduling scheduling_from_string(const std::string& name) {
  return parse_enum(name, {Scheduling::fr_fcfs, Scheduling::in_order});
}
Arbitration arbitration_from_string(const std::string& name) {
  return parse_enum(name, {Arbitration::round_robin, Arbitration::fixed});
}

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names = {"ddr3-1600-x16", "ddr4-2400-x64", "ddr4-3200-x64", "lpddr4-4266-x32"};
  return names;
}

DramConfig preset(const std::string& name) {
  const auto it = presets().find(name);
  if (it == presets().end())
    throw params::ParamError("no DRAM preset '" + name + "' (allowed: " + join(preset_names()) + ")");
  DramConfig cfg;
  cfg.preset = name;
  cfg.t = it->second();
  // A device without bank groups keeps a burst's accesses in one row of one bank (as Xilinx
  // MIG's DDR3 default, ROW_BANK_COLUMN); with bank groups, consecutive accesses rotate over
  // the groups (tCCD_S, not tCCD_L, between them).
  if (name.rfind("ddr3", 0) == 0) cfg.c.mapping = Mapping::rbc;
  // The ports as wide as one column access (as MIG's user interface: 8 beats of the DRAM bus a
  // clock): an AXI burst of 16 beats is 16 accesses.
  cfg.c.axi_beat_bytes = int(cfg.t.access_bytes());
  return cfg;
}

void declare_params(params::ParamTree& tree, const std::string& prefix, const std::string& preset_name) {
  const DramConfig d = preset(preset_name);
  const std::string p = prefix + ".";
  tree.real(p + "tCK_ps", 250, 5000, d.t.tCK_ps, "ps", "DRAM clock period (data moves on both edges)");
  for (const IntField& f : int_fields()) {
    if (f.choices.empty()) {
      tree.integer(p + f.name, f.lo, f.hi, d.t.*f.member, f.unit, f.description);
      continue;
    }
    params::Param q;
    q.path = p + f.name, q.kind = params::Kind::integer, q.unit = f.unit, q.description = f.description;
    for (int c : f.choices) q.choices.push_back(std::to_string(c));
    q.fallback = std::to_string(d.t.*f.member);
    tree.add(std::move(q));
  }
  const ControllerConfig& c = d.c;
  tree.choice(p + "mapping", {"rcb", "rbc", "brc"}, to_string(c.mapping),
              "address bits, high to low: rcb row|column|bank (bursts rotate over banks), rbc row|bank|column, "
              "brc bank|row|column");
  tree.choice(p + "policy", {"open", "closed"}, to_string(c.policy),
              "open: a row stays open until another row of its bank is needed; closed: precharged after an "
              "access unless a queued one hits it");
  tree.choice(p + "scheduler", {"fr-fcfs", "in-order"}, to_string(c.scheduling),
              "fr-fcfs: row hits first, then the access that can go first; in-order: arrival order");
  tree.integer(p + "queue_depth", 1, 256, c.queue_depth, "accesses", "column accesses the scheduler chooses from");
  tree.integer(p + "hit_cap", 1, 1024, c.hit_cap, "accesses",
               "FR-FCFS: accesses served ahead of the oldest before the oldest is served");
  tree.integer(p + "rw_batch", 1, 1024, c.rw_batch, "accesses",
               "FR-FCFS: column accesses in one direction while the other direction waits");
  tree.choice(p + "arbiter", {"round-robin", "fixed"}, to_string(c.arbitration),
              "ports' arbiter: round-robin, or fixed priority (port 0 first)");
  params::Param beat;
  beat.path = p + "axi_beat_bytes", beat.kind = params::Kind::integer, beat.unit = "bytes";
  beat.choices = {"4", "8", "16", "32", "64", "128"}, beat.fallback = std::to_string(c.axi_beat_bytes);
  beat.description = "AXI data width of a port";
  tree.add(std::move(beat));
  tree.integer(p + "axi_burst_len", 1, 256, c.axi_burst_len, "beats",
               "longest AXI burst a transaction is split into (INCR; 4 KB boundaries kept)");
  tree.flag(p + "gather", c.gather,
            "TLM: b_transport waits one delta so that every port's calls of an instant are arbitrated together");
}

DramConfig read_params(const params::ParamView& v, const std::string& preset_name) {
  DramConfig cfg = preset(preset_name);
  cfg.t.tCK_ps = v.real("tCK_ps");
  for (const IntField& f : int_fields()) cfg.t.*f.member = int(v.integer(f.name));
  ControllerConfig& c = cfg.c;
  c.mapping = mapping_from_string(v.text("mapping"));
  c.policy = policy_from_string(v.text("policy"));
  c.scheduling = scheduling_from_string(v.text("scheduler"));
  c.arbitration = arbitration_from_string(v.text("arbiter"));
  c.queue_depth = int(v.integer("queue_depth"));
  c.hit_cap = int(v.integer("hit_cap"));
  c.rw_batch = int(v.integer("rw_batch"));
  c.axi_beat_bytes = int(v.integer("axi_beat_bytes"));
  c.axi_burst_len = int(v.integer("axi_burst_len"));
  c.gather = v.flag("gather");
  const std::string path = v.path("x");
  check(cfg, path.substr(0, path.size() - 2));
  return cfg;
}

void check(const DramConfig& cfg, const std::string& prefix) {
  const DeviceTiming& t = cfg.t;
  const std::string p = prefix + ".";
  auto refuse = [&](const std::string& what) { throw params::ParamError(what); };
  if (t.banks % t.bank_groups)
    refuse(p + "bank_groups " + std::to_string(t.bank_groups) + " does not divide " + p + "banks " +
           std::to_string(t.banks) + " (allowed: a divisor of the banks)");
  if (t.access_bytes() > t.page_bytes())
    refuse(p + "BL " + std::to_string(t.BL) + " beats of " + std::to_string(t.width_bits) +
           " bits is more than a row of " + p + "columns " + std::to_string(t.columns) +
           " (allowed: BL at most the columns)");
  if (t.CWL > t.CL)
    refuse(p + "CWL " + std::to_string(t.CWL) + " is above " + p + "CL " + std::to_string(t.CL) +
           " (allowed: CWL <= CL, as every JEDEC speed bin)");
  if (t.tRFC >= t.tREFI)
    refuse(p + "tRFC " + std::to_string(t.tRFC) + " is not shorter than " + p + "tREFI " +
           std::to_string(t.tREFI) + " (allowed: tRFC < tREFI, or the device does nothing but refresh)");
  if (t.tRRD_L < t.tRRD_S || t.tCCD_L < t.tCCD_S || t.tWTR_L < t.tWTR_S)
    refuse(p + "tRRD_L/tCCD_L/tWTR_L below their _S (allowed: the same bank group at least as slow as another)");
  if (t.tCCD_S < t.burst_cycles())
    refuse(p + "tCCD_S " + std::to_string(t.tCCD_S) + " is shorter than a burst (BL/2 = " +
           std::to_string(t.burst_cycles()) + " tCK) (allowed: tCCD_S >= BL/2)");
  if (!power_of_two(t.capacity()))
    refuse(p + "rows/columns/banks/ranks/width_bits: a capacity that is not a power of two");
  const std::uint32_t beat = std::uint32_t(cfg.c.axi_beat_bytes);
  if (beat * std::uint32_t(cfg.c.axi_burst_len) > 4096)
    refuse(p + "axi_burst_len " + std::to_string(cfg.c.axi_burst_len) + " x " + p + "axi_beat_bytes " +
           std::to_string(beat) + " is more than 4096 bytes (allowed: an AXI burst within one 4 KB page)");
}

}  // namespace lensvp::dram
