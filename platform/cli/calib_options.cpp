#include "cli/calib_options.h"

#include <iomanip>
#include <sstream>

#include "calib/config_file.h"
#include "cli/commands.h"

namespace lensvp::cli {

core::CorrectionConfig apply_config_file(const std::string& path, const CLI::App& cmd, double& k, std::string& centre,
                                         std::string& norm) {
  const core::CorrectionConfig file = calib::read_config(path);
  if (cmd.get_option("--k")->count() == 0) k = file.k;
  if (cmd.get_option("--centre")->count() == 0) {
    std::ostringstream c;
    c.precision(17);
    c << file.centre_x << "," << file.centre_y;
    centre = c.str();
  }
  if (cmd.get_option("--norm")->count() == 0) norm = core::to_string(file.norm);
  return file;
}

void check_config_size(const core::CorrectionConfig& file, const std::string& path, int width, int height) {
  if (file.width != width || file.height != height)
    throw UsageError("config '" + path + "' is for " + std::to_string(file.width) + "x" + std::to_string(file.height) +
                     " images, this one is " + std::to_string(width) + "x" + std::to_string(height) +
                     " (k is normalised to the image size)");
}

nlohmann::json straightness_json(const std::optional<calib::Straightness>& s, calib::BoardSize board) {
  nlohmann::json j{{"board", board.str()}, {"found", s.has_value()}};
  if (s) {
    j["rms_px"] = s->rms_px;
    j["worst_px"] = s->worst_px;
    j["lines"] = s->lines;
    j["corners"] = s->corners;
  }
  return j;
}

calib::BoardSize board_option(const std::string& text) {
  try {
    return calib::parse_board(text);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--board: ") + e.what());
  }
}

}  // namespace lensvp::cli

namespace lensvp::cli {

nlohmann::json frame_straightness_json(const cv::Mat& frame, const std::string& board) {
  const calib::BoardSize b = board_option(board);
  if (frame.empty()) return straightness_json(std::nullopt, b);
  const calib::CornerSearch s = calib::find_corners(frame, b, false);
  return straightness_json(s.found ? std::optional(calib::straightness(s.corners, b)) : std::nullopt, b);
}

std::string straightness_line(const nlohmann::json& s, const std::string& where) {
  if (!s.at("found").get<bool>()) return "";
  std::ostringstream l;
  l << std::fixed << std::setprecision(3) << "  straightness of " << where << "'s " << s["board"].get<std::string>()
    << " board: RMS " << s["rms_px"].get<double>() << " px, worst " << s["worst_px"].get<double>() << " px\n";
  return l.str();
}

}  // namespace lensvp::cli
