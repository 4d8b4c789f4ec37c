// lensvp energy [--json]: the 2010 paper's quality comparison, FIR bank vs bilinear.
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "resampler_core/spectral.h"

namespace lensvp::cli {

Runner add_energy_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("energy", "spectral energy kept by the fine resampler vs bilinear (the 2010 paper's measure)");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "print the figures as one JSON object");
  return [json] {
    const std::pair<const char*, resampler::EnergyComparison> runs[] = {{"lines", resampler::lines_comparison()},
                                                                       {"barrel", resampler::barrel_comparison()}};
    if (*json) {
      nlohmann::json j;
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
    std::cout << "power-spectrum energy kept (resampled / source, DC excluded); FIR = 7-tap Lanczos bank, 16 phases\n"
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
