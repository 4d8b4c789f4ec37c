// The configuration file `lensvp calibrate --config FILE` writes and `lensvp correct` /
// `lensvp run --config FILE` read: the correction (k, centre, normalisation, image size) and
// the register values the firmware programs for it, as one JSON object (README: "Config file").
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/mapping.h"

namespace lensvp::calib {

constexpr int kConfigVersion = 1;
// A configuration file larger than this is refused (it is a few hundred bytes).
constexpr std::size_t kMaxConfigBytes = 1 << 20;

// The file's object: {"lensvp_config": 1, "width", "height", "k", "centre": [x, y], "norm",
// "firmware": {...}, "calibration": provenance}.  The firmware values come from
// core::make_pipeline_params (which validates cfg): k_q16 (Q16.16), cx2/cy2 (Q.1 half
// pixels), norm_mode (LENSVP_FW_NORM_*), norm/norm_shift (the NORM and NORM_SHIFT registers).
nlohmann::json config_json(const core::CorrectionConfig& cfg, const nlohmann::json& calibration = nlohmann::json::object());
// Writes it; refuses an existing file unless `force`.
void write_config(const std::string& path, const nlohmann::json& j, bool force);

// Reads and validates a file: the correction it holds, its centre exact in half pixels.
// Throws std::invalid_argument naming the file and the key when it is unreadable, lacks a
// key, or its firmware values disagree with its k / centre / norm (hand-edited: regenerate).
core::CorrectionConfig read_config(const std::string& path);

// A C header for building a firmware image: LENSVP_FW_CALIBRATED_APPLY(c) sets the size,
// normalisation, centre and k of a struct lensvp_fw_config (sw/include/lensvp_fw.h) that
// lensvp_fw_default_config filled (the other fields stay its defaults).
std::string firmware_header(const core::CorrectionConfig& cfg, const std::string& provenance);

// Writes text to a new file (refuses an existing one unless `force`).
void write_text_file(const std::string& path, const std::string& text, bool force);

}  // namespace lensvp::calib
