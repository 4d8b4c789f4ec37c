#include "resampling_unit/bram_budget.h"

#include "resampler_core/mesh.h"

namespace lensvp::models {

BramBudget bram_budget(const BramDevice& dev, const LineBufferGeometry& buffer, int mesh_rects, int phases) {
  BramBudget b;
  b.line_buffer = buffer.blocks(dev);
  b.mesh = 2 * blocks_for(dev, mesh_rects, resampler::kCoeffBitsPerDirection).blocks;
  b.fir_bank = 2 * blocks_for(dev, phases * buffer.taps, 16).blocks;  // Q1.14 coefficients
  return b;
}

std::vector<MemoryCost> unit_memories(const BramDevice& dev, const LineBufferGeometry& buffer, int mesh_rects,
                                      int phases) {
  std::vector<MemoryCost> m;
  m.push_back({"line_buffer", buffer.memories(), buffer.slots() * buffer.width, buffer.sample_bits,
               buffer.memory_footprint(dev)});
  m.push_back({"mesh", 2, mesh_rects, resampler::kCoeffBitsPerDirection,
               blocks_for(dev, mesh_rects, resampler::kCoeffBitsPerDirection)});
  m.push_back({"fir_bank", 2, phases * buffer.taps, 16, blocks_for(dev, phases * buffer.taps, 16)});
  return m;
}

std::string MultiplierCost::reason() const {
  if (fits()) return "";
  return std::to_string(total()) + " multipliers needed (" + std::to_string(channels) + " channel(s) x (" +
         std::to_string(vertical) + " vertical + " + std::to_string(horizontal) + " horizontal)), the " + device_name +
         " has " + std::to_string(device) + " MULT18X18";
}

BramBudget paper_bram_budget(const BramDevice& dev) {
  LineBufferGeometry g;
  g.width = 256;
  g.lines = 31;
  g.taps = 7;
  g.channels = 1;
  return bram_budget(dev, g, (256 / 64) * (1024 / 64), 16);
}

}  // namespace lensvp::models
