// lensvp lut [--dump FILE]: the magnification LUT's accuracy, and its stored words.
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/commands.h"
#include "cli/outputs.h"
#include "fileio/safe_file.h"
#include "core/magnification.h"

namespace lensvp::cli {

Runner add_lut_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("lut", "accuracy of the 256-entry magnification LUT; --dump writes its entries");
  auto dump = std::make_shared<std::string>();
  auto force = std::make_shared<bool>(false);
  cmd->add_option("--dump", *dump, "write the stored entries as CSV: index,stored_bits,stored_value,exact_m");
  cmd->add_flag("--force", *force, "overwrite the --dump file if it exists");
  return [dump, force, cmd] {
    if (cmd->get_option("--dump")->count()) OutputPaths(*force).file("--dump", *dump);
    const core::MagnificationLut lut;
    const auto acc = lut.accuracy();
    std::cout << std::setprecision(6) << "magnification LUT: 256 entries x 16 bits (M in Q1.17, leading 1 implicit), "
              << "input k*r_u^2 in Q0.16\n"
              << "worst-case accuracy: " << std::fixed << std::setprecision(2) << acc.bits << " bits (|error| "
              << std::scientific << std::setprecision(3) << acc.worst_abs_error << ") at k*r_u^2 = " << std::fixed
              << std::setprecision(6) << acc.worst_input / 65536.0 << " (input 0x" << std::hex << acc.worst_input
              << std::dec << ", entry " << (acc.worst_input >> 8) << ")\n";
    if (!dump->empty()) {
      std::ostringstream out;
      out << "index,stored_bits,stored_value,exact_m\n" << std::setprecision(17);
      for (int i = 0; i < core::MagnificationLut::kEntries; ++i) {
        const std::uint16_t w = lut.stored(i);
        out << i << ",0x" << std::hex << std::setw(4) << std::setfill('0') << w << std::dec << std::setfill(' ') << ","
            << core::MagnificationLut::stored_value(w) << "," << core::magnification_exact(i / 256.0) << "\n";
      }
      try {
        fileio::write_file(*dump, out.str());
      } catch (const std::runtime_error& e) {
        throw UsageError(std::string("--dump: ") + e.what());
      }
      std::cout << "wrote " << core::MagnificationLut::kEntries << " entries to " << *dump << "\n";
    }
    return 0;
  };
}

}  // namespace lensvp::cli
