// lensvp energy [--taps N --phases P --window W] [--json]: the 2010 paper's quality comparison,
// FIR bank vs bilinear.
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <nlohmann/json.hpp>

#include "cli/checked_options.h"
#include "cli/commands.h"
#include "resampler_core/spectral.h"

namespace lensvp::cli {

Runner add_energy_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("energy", "spectral energy kept by the fine resampler vs bilinear (the 2010 paper's measure)");
  struct Options {
    bool json = false;
    int taps = 7, phases = 16;
    std::string window = "lanczos";
  };
  auto o = std::make_shared<Options>();
  cmd->add_flag("--json", o->json, "print the figures as one JSON object");
  cmd->add_option("--taps", o->taps, "FIR taps")->check(range(2, 16))->capture_default_str();
  cmd->add_option("--phases", o->phases, "FIR sub-pixel phases")->check(range(2, 256))->capture_default_str();
  cmd->add_option("--window", o->window, "FIR window: lanczos | hann | blackman")
      ->check(one_of({"lanczos", "hann", "blackman"}))->capture_default_str();
  return [o] {
    const resampler::FirBank bank = resampler::make_fir_bank(o->taps, o->phases, resampler::window_from_string(o->window));
    const std::pair<const char*, resampler::EnergyComparison> runs[] = {{"lines", resampler::lines_comparison(bank)},
                                                                       {"barrel", resampler::barrel_comparison(bank)}};
    if (o->json) {
      nlohmann::json j;
      j["fir"] = {{"taps", o->taps}, {"phases", o->phases}, {"window", o->window}};
      for (const auto& [key, c] : runs)
        j[key] = {{"image", c.name},
                  {"width", c.width},
                  {"height", c.height},
                  {"fir_percent", 100 * c.fir_ratio},
                  {"bilinear_percent", 100 * c.bilinear_ratio},
                  {"paper_fir_percent", 100 * c.paper_fir},
                  {"paper_bilinear_percent", 100 * c.paper_bilinear}};
      std::cout << j.dump(2) << "\n";
      return 0;
    }
    std::cout << "power-spectrum energy kept (resampled / source, DC excluded); FIR = " << o->taps << "-tap " << o->window
              << " bank, " << o->phases << " phases (the paper's figures are for 7-tap lanczos, 16 phases)\n"
              << std::left << std::setw(50) << "image" << std::right << std::setw(10) << "FIR" << std::setw(10)
              << "bilinear" << std::setw(12) << "paper FIR" << std::setw(16) << "paper bilinear" << "\n"
              << std::fixed << std::setprecision(2);
    for (const auto& [key, c] : runs) {
      std::ostringstream name;
      name << c.name << " " << c.width << "x" << c.height;
      std::cout << std::left << std::setw(50) << name.str() << std::right << std::setw(8) << 100 * c.fir_ratio << " %"
                << std::setw(8) << 100 * c.bilinear_ratio << " %" << std::setw(10) << 100 * c.paper_fir << " %"
                << std::setw(14) << 100 * c.paper_bilinear << " %\n";
    }
    return 0;
  };
}

}  // namespace lensvp::cli
