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

BramBudget paper_bram_budget(const BramDevice& dev) {
  LineBufferGeometry g;
  g.width = 256;
  g.lines = 31;
  g.taps = 7;
  g.channels = 1;
  return bram_budget(dev, g, (256 / 64) * (1024 / 64), 16);
}

}  // namespace lensvp::models
