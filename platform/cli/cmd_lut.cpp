// lensvp lut [--dump FILE]: the magnification LUT's accuracy, and its stored words.
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "core/magnification.h"

namespace lensvp::cli {

Runner add_lut_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("lut", "accuracy of the 256-entry magnification LUT; --dump writes its entries");
  auto dump = std::make_shared<std::string>();
  auto force = std::make_shared<bool>(false);
  cmd->add_option("--dump", *dump, "write the stored entries as CSV: index,stored_bits,stored_value,exact_m");
  cmd->add_flag("--force", *force, "overwrite the --dump file if it exists");
  return [dump, force] {
    const core::MagnificationLut lut;
    const auto acc = lut.accuracy();
    std::cout << std::setprecision(6) << "magnification LUT: 256 entries x 16 bits (M in Q1.17, leading 1 implicit), "
              << "input k*r_u^2 in Q0.16\n"
              << "worst-case accuracy: " << std::fixed << std::setprecision(2) << acc.bits << " bits (|error| "
              << std::scientific << std::setprecision(3) << acc.worst_abs_error << ") at k*r_u^2 = " << std::fixed
              << std::setprecision(6) << acc.worst_input / 65536.0 << " (input 0x" << std::hex << acc.worst_input
              << std::dec << ", entry " << (acc.worst_input >> 8) << ")\n";
    if (!dump->empty()) {
      if (!*force && std::filesystem::exists(*dump)) throw UsageError("'" + *dump + "' exists; pass --force to overwrite it");
      std::ofstream out(*dump);
      if (!out) throw UsageError("cannot write '" + *dump + "'");
      out << "index,stored_bits,stored_value,exact_m\n" << std::setprecision(17);
      for (int i = 0; i < core::MagnificationLut::kEntries; ++i) {
        const std::uint16_t w = lut.stored(i);
        out << i << ",0x" << std::hex << std::setw(4) << std::setfill('0') << w << std::dec << std::setfill(' ') << ","
            << core::MagnificationLut::stored_value(w) << "," << core::magnification_exact(i / 256.0) << "\n";
      }
      if (!out) throw UsageError("error writing '" + *dump + "'");
      std::cout << "wrote " << core::MagnificationLut::kEntries << " entries to " << *dump << "\n";
    }
    return 0;
  };
}

}  // namespace lensvp::cli
