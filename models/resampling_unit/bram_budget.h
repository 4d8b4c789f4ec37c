// Block RAMs of a resampling unit (Přibyl & Zemčík 2010, Table 2): the line buffer, the two
// displacement units' coefficient memories (rectangles x 41 bits: D0, DC0, DR, DDC) and the
// two FIR banks (phases x taps x 16 bits).  One costing for the board and for `lensvp mesh`.
#pragma once

#include <string>
#include <vector>

#include "block_ram/bram_geometry.h"
#include "line_buffer/line_buffer.h"

namespace lensvp::models {

struct BramBudget {
  int line_buffer = 0, mesh = 0, fir_bank = 0;
  int total() const { return line_buffer + mesh + fir_bank; }
};
BramBudget bram_budget(const BramDevice& dev, const LineBufferGeometry& buffer, int mesh_rects, int phases);
// The paper's configuration (Table 2: 256x1024 grey, 31 lines, 64-px squares, 7 taps x 16 phases):
// 14 + 4 + 2 = 20 blocks of the XC2V1000's 40.
BramBudget paper_bram_budget(const BramDevice& dev);

// The same budget memory by memory: which memory, how many of it, its geometry and blocks.
struct MemoryCost {
  std::string name;  // "line_buffer", "mesh", "fir_bank"
  int count = 0;     // identical memories (line buffer: channels x taps; mesh, FIR: one a direction)
  int words = 0, width_bits = 0;
  BramFootprint each{};  // blocks and aspect of one
  int blocks() const { return count * each.blocks; }
};
std::vector<MemoryCost> unit_memories(const BramDevice& dev, const LineBufferGeometry& buffer, int mesh_rects,
                                      int phases);

// The FIR units' multipliers: `vertical` and `horizontal` per channel (the datapath's
// v_multipliers, h_multipliers), one set a channel, each an 18x18 hard multiplier (16-bit
// samples x Q1.14 coefficients), against the device's.
struct MultiplierCost {
  int vertical = 7, horizontal = 7, channels = 3, device = 0;
  std::string device_name;
  int total() const { return channels * (vertical + horizontal); }
  bool fits() const { return total() <= device; }
  // Why not, in one line ("" when it fits).
  std::string reason() const;
};

}  // namespace lensvp::models
