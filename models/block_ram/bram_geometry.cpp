#include "block_ram/bram_geometry.h"

#include <stdexcept>

namespace lensvp::models {

BramDevice spartan2_xc2s200() {
  // 2,352 slices (1,176 CLBs of 2); dual-port LUT RAM only as RAM16X1D (Xilinx DS001).
  return {"Spartan-II XC2S200", 14, 4096, {{4096, 1}, {2048, 2}, {1024, 4}, {512, 8}, {256, 16}}, 0, 16, 2352};
}

BramDevice virtex2_xc2v1000() {
  return {"Virtex-II XC2V1000",
          40,
          18 * 1024,
          {{16384, 1}, {8192, 2}, {4096, 4}, {2048, 9}, {1024, 18}, {512, 36}},
          40,     // MULT18X18 blocks
          64,     // RAM16X1D, RAM32X1D, RAM64X1D (Xilinx DS031)
          5120};  // slices
}

namespace {
long long ceil_div(long long a, long long b) { return (a + b - 1) / b; }
}  // namespace

BramFootprint blocks_for(const BramDevice& dev, int depth_words, int width_bits) {
  if (depth_words <= 0 || width_bits <= 0)
    throw std::invalid_argument("blocks_for: memory size must be positive, got " +
                                std::to_string(depth_words) + " words x " + std::to_string(width_bits) +
                                " bits");
  if (dev.aspects.empty()) throw std::invalid_argument("blocks_for: device '" + dev.name + "' has no aspects");
  BramFootprint best{0, {0, 0}};
  long long best_blocks = -1;
  for (const Aspect& a : dev.aspects) {
    long long n = ceil_div(depth_words, a.depth) * ceil_div(width_bits, a.width);
    if (best_blocks < 0 || n < best_blocks) {  // strict: the first of equals stays
      best_blocks = n;
      best.aspect = a;
    }
  }
  best.blocks = static_cast<int>(best_blocks);
  return best;
}

BramFootprint dual_port_footprint(const BramDevice& dev, int depth_words, int width_bits) {
  if (depth_words <= 0 || width_bits <= 0 || depth_words > dev.lut_ram_depth) return blocks_for(dev, depth_words, width_bits);
  int primitive = 16;
  while (primitive < depth_words) primitive *= 2;
  return {0, {primitive, 1}, width_bits * (primitive / 16)};
}

int blocks_for_lines(const BramDevice& dev, int lines, int words_per_line, int width_bits) {
  if (lines <= 0)
    throw std::invalid_argument("blocks_for_lines: line count must be positive, got " + std::to_string(lines));
  return lines * blocks_for(dev, words_per_line, width_bits).blocks;
}

}  // namespace lensvp::models
