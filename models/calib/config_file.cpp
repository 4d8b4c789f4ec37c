#include "calib/config_file.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/mapping.h"
#include "fileio/safe_file.h"

namespace lensvp::calib {

namespace {

// LENSVP_FW_NORM_CORNER / LENSVP_FW_NORM_EDGE (sw/include/lensvp_fw.h).
unsigned fw_norm_mode(core::Normalisation n) { return n == core::Normalisation::edge ? 1u : 0u; }

nlohmann::json firmware_json(const core::CorrectionConfig& cfg) {
  const core::PipelineParams p = core::make_pipeline_params(cfg);
  return {{"k_q16", p.k_q16}, {"cx2", p.cx2},     {"cy2", p.cy2},
          {"norm_mode", fw_norm_mode(cfg.norm)}, {"norm", p.norm}, {"norm_shift", p.norm_shift}};
}

}  // namespace

nlohmann::json config_json(const core::CorrectionConfig& cfg, const nlohmann::json& calibration) {
  const core::PipelineParams p = core::make_pipeline_params(cfg);
  nlohmann::json j;
  j["lensvp_config"] = kConfigVersion;
  j["width"] = cfg.width;
  j["height"] = cfg.height;
  j["k"] = cfg.k;
  j["centre"] = {p.cx2 / 2.0, p.cy2 / 2.0};  // as the hardware holds it
  j["norm"] = core::to_string(cfg.norm);
  j["firmware"] = firmware_json(cfg);
  j["calibration"] = calibration;
  return j;
}

void write_text_file(const std::string& path, const std::string& text, bool force) {
  if (!force && std::filesystem::exists(path)) throw std::invalid_argument("'" + path + "' exists; pass --force to overwrite it");
  try {
    fileio::write_file(path, text);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
}

void write_config(const std::string& path, const nlohmann::json& j, bool force) {
  write_text_file(path, j.dump(2) + "\n", force);
}

core::CorrectionConfig read_config(const std::string& path) {
  const std::string text = fileio::read_bounded(path, "config", kMaxConfigBytes);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument("config '" + path + "' is not JSON (" + std::string(e.what()) + ")");
  }
  const auto where = "config '" + path + "'";
  core::CorrectionConfig cfg;
  try {
    if (!j.is_object() || !j.contains("lensvp_config") || !j["lensvp_config"].is_number_integer() ||
        j["lensvp_config"] != kConfigVersion)
      throw std::invalid_argument(where + " is not a lensvp configuration (\"lensvp_config\": " +
                                  std::to_string(kConfigVersion) + " missing" +
                                  (j.is_object() && j.contains("lensvp_config") ? "; it says " + j["lensvp_config"].dump()
                                                                                : std::string()) + ")");
    // Integers that are integers in range, numbers that are finite; messages quote the file.
    const auto size = [&](const char* key) {
      const nlohmann::json& v = j.at(key);
      if (!v.is_number_integer() || v < 1 || v > core::kMaxDimension)
        throw std::invalid_argument(where + ": \"" + key + "\": " + v.dump() + " is not an image size (an integer 1.." +
                                    std::to_string(core::kMaxDimension) + ")");
      return v.get<int>();
    };
    const auto number = [&](const nlohmann::json& v, const std::string& key) {
      if (!v.is_number() || !std::isfinite(v.get<double>()))
        throw std::invalid_argument(where + ": \"" + key + "\": " + v.dump() + " is not a finite number");
      return v.get<double>();
    };
    cfg.width = size("width");
    cfg.height = size("height");
    cfg.k = number(j.at("k"), "k");
    const auto& c = j.at("centre");
    if (!c.is_array() || c.size() != 2) throw std::invalid_argument(where + ": \"centre\" is not [x, y]");
    cfg.centre_x = number(c[0], "centre");
    cfg.centre_y = number(c[1], "centre");
    cfg.norm = core::normalisation_from_string(j.at("norm").get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
  if (std::round(2 * cfg.centre_x) != 2 * cfg.centre_x || std::round(2 * cfg.centre_y) != 2 * cfg.centre_y)
    throw std::invalid_argument(where + ": \"centre\" is not in half pixels");
  // (a negative centre would mean "the image centre" to the core: not what the file says)
  if (cfg.centre_x < 0 || cfg.centre_y < 0 || cfg.centre_x > cfg.width - 1 || cfg.centre_y > cfg.height - 1)
    throw std::invalid_argument(where + ": \"centre\" [" + std::to_string(cfg.centre_x) + ", " +
                                std::to_string(cfg.centre_y) + "] is outside the image");
  nlohmann::json fw;
  try {
    fw = firmware_json(cfg);  // validates k, centre, size
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
  if (j.contains("firmware") && j["firmware"] != fw)
    throw std::invalid_argument(where + ": its \"firmware\" values " + j["firmware"].dump() + " disagree with its k, centre, norm (" +
                                fw.dump() + "); regenerate it with lensvp calibrate");
  return cfg;
}

std::string firmware_header(const core::CorrectionConfig& cfg, const std::string& provenance) {
  const core::PipelineParams p = core::make_pipeline_params(cfg);
  std::ostringstream h;
  h << "/* Boot configuration of the lens-distortion correction firmware, written by lensvp calibrate.\n"
    << " * " << provenance << "\n"
    << " * k = " << cfg.k << " (" << core::to_string(cfg.norm) << " normalisation), centre " << p.cx2 / 2.0 << ","
    << p.cy2 / 2.0 << " px, " << cfg.width << "x" << cfg.height << ".\n"
    << " * At boot the firmware derives NORM = " << p.norm << ", NORM_SHIFT = " << p.norm_shift << " from the size. */\n"
    << "#ifndef LENSVP_FW_CALIBRATED_H\n#define LENSVP_FW_CALIBRATED_H\n\n#include \"lensvp_fw.h\"\n#include \"lensvp_regs.h\"\n\n"
    << "/* Sets the calibrated fields of a boot configuration; the rest keep lensvp_fw_default_config's. */\n"
    << "#define LENSVP_FW_CALIBRATED_APPLY(c) do { \\\n"
    << "    (c)->width = " << cfg.width << "u; (c)->height = " << cfg.height << "u; \\\n"
    << "    (c)->norm_mode = " << (cfg.norm == core::Normalisation::edge ? "LENSVP_FW_NORM_EDGE" : "LENSVP_FW_NORM_CORNER")
    << "; \\\n"
    << "    (c)->cx2 = " << p.cx2 << "; (c)->cy2 = " << p.cy2 << "; /* centre, Q.1 half pixels */ \\\n"
    << "    (c)->k_q16 = " << p.k_q16 << "u; /* k, Q16.16 */ \\\n"
    << "  } while (0)\n\n"
    << "#endif /* LENSVP_FW_CALIBRATED_H */\n";
  return h.str();
}

}  // namespace lensvp::calib
