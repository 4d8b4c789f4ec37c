// What `calibrate`, `correct` and `run` share about calibration: --config FILE (read side)
// and straightness as JSON.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "calib/chessboard.h"
#include "calib/straightness.h"
#include "core/mapping.h"

namespace lensvp::cli {

// Loads --config FILE (calib::read_config) into the command's k / centre / norm values, except
// those given on the command line (explicit options override the file).  Returns the file's
// correction (its size for check_config_size).
core::CorrectionConfig apply_config_file(const std::string& path, const CLI::App& cmd, double& k, std::string& centre,
                                         std::string& norm);
// The file was made for one image size: refuse another.
void check_config_size(const core::CorrectionConfig& file, const std::string& path, int width, int height);

// {"board", "found", "rms_px", "worst_px", "lines", "corners"} (no figures when not found).
nlohmann::json straightness_json(const std::optional<calib::Straightness>& s, calib::BoardSize board);

// The board as an option value ("9x6"), as a UsageError when it is malformed.
calib::BoardSize board_option(const std::string& text);

}  // namespace lensvp::cli

namespace lensvp::cli {
// Straightness of the board in a displayed frame (straightness_json), and its summary line
// ("" when no board is there).
nlohmann::json frame_straightness_json(const cv::Mat& frame, const std::string& board);
std::string straightness_line(const nlohmann::json& s, const std::string& where);
}  // namespace lensvp::cli
