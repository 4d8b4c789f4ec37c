// Resources in --stats and `lensvp mesh --json`: block RAMs memory by memory (which memory, how
// many, geometry, aspect, blocks) and the FIR units' multipliers against the device.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "block_ram/bram_geometry.h"
#include "resampling_unit/bram_budget.h"

namespace lensvp::platform {

inline nlohmann::json memory_json(int count, int words, int width_bits, const models::BramFootprint& each) {
  nlohmann::json j = {{"count", count},
                      {"words", words},
                      {"width_bits", width_bits},
                      {"aspect", std::to_string(each.aspect.depth) + "x" + std::to_string(each.aspect.width)},
                      {"blocks_each", each.blocks},
                      {"blocks", count * each.blocks}};
  if (each.lut_ram_slices > 0) {  // distributed RAM (models::dual_port_footprint)
    j["kind"] = "distributed";
    j["primitive"] = "RAM" + std::to_string(each.aspect.depth) + "X1D";
    j["lut_ram_slices"] = count * each.lut_ram_slices;
  }
  return j;
}

// {"line_buffer": {...}, "mesh": {...}, "fir_bank": {...}}: flattens as bram_memories.mesh.blocks.
inline nlohmann::json memories_json(const std::vector<models::MemoryCost>& m) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& c : m) j[c.name] = memory_json(c.count, c.words, c.width_bits, c.each);
  return j;
}

inline nlohmann::json multipliers_json(const models::MultiplierCost& m, int initiation_interval) {
  return {{"vertical_per_channel", m.vertical},
          {"horizontal_per_channel", m.horizontal},
          {"channels", m.channels},
          {"total", m.total()},
          {"device", m.device},
          {"kind", "MULT18X18"},
          {"fits_device", m.fits()},
          {"reason", m.fits() ? nlohmann::json(nullptr) : nlohmann::json(m.reason())},
          {"initiation_interval", initiation_interval}};
}

}  // namespace lensvp::platform
