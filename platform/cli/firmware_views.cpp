#include "cli/firmware_views.h"

#include <cmath>

#include "board/board.h"
#include "cli/options.h"

namespace lensvp::cli {

FirmwareViews::FirmwareViews(const std::string& itrace, const std::string& coverage)
    : itrace_path_(itrace), coverage_path_(coverage) {
  if (!coverage_path_.empty()) {
    addr2line_ = rv32::find_addr2line();
    if (addr2line_.empty())
      throw UsageError("--coverage maps the image's pcs to source lines with riscv64-unknown-elf-addr2line, which is "
                       "not on PATH (Debian: binutils-riscv64-unknown-elf; scripts/deps installs it)");
  }
}

void FirmwareViews::attach(const platform::CpuProbes& cpu, double t0_us, double t1_us, std::uint64_t max_bytes) {
  if (!cpu.core || !cpu.image)
    throw UsageError(std::string(!itrace_path_.empty() ? "--itrace" : "--coverage") +
                     " follows the rv32 image's instructions: give --firmware [FILE.elf] (not --firmware host)");
  image_ = cpu.image;
  rv32::Core& core = *cpu.core;
  const double cycle_us = cpu.cpu_clock.period().to_seconds() * 1e6;
  try {
    if (!itrace_path_.empty()) {
      itrace_file_ = std::make_unique<fileio::OutputFile>(itrace_path_);
      const auto first = std::uint64_t(std::ceil(t0_us / cycle_us - 1e-9));
      const auto last = std::isfinite(t1_us) ? std::uint64_t(std::floor(t1_us / cycle_us + 1e-9)) : ~std::uint64_t(0);
      itrace_ = std::make_unique<rv32::InstructionTrace>(itrace_file_->stream(), cpu.image, cycle_us, first, last, max_bytes);
    }
    if (!coverage_path_.empty()) coverage_file_ = std::make_unique<fileio::OutputFile>(coverage_path_);
  } catch (const std::runtime_error& e) {
    throw UsageError(std::string(itrace_file_ ? "--coverage: " : "--itrace: ") + e.what());
  }
  if (!coverage_path_.empty()) coverage_ = std::make_unique<rv32::Coverage>(cpu.ram_base, cpu.ram_size);
  rv32::InstructionTrace* t = itrace_.get();
  rv32::Coverage* c = coverage_.get();
  core.on_retire = [t, c, &core](std::uint32_t pc, const rv32::Core::Decoded& d) {
    if (t) t->retired(core, pc, d);
    if (c) c->count(pc);
  };
}

void FirmwareViews::finish(nlohmann::json& traces, nlohmann::json& stats) {
  const char* option = "--itrace";
  try {
    if (itrace_) {
      traces["itrace"] = {{"file", itrace_path_}, {"lines", itrace_->lines()}, {"truncated", itrace_->truncated()}};
      itrace_file_->finish();
    }
    if (coverage_) {
      option = "--coverage";
      coverage_file_->stream() << coverage_->lcov(*image_, addr2line_, "lensvp");
      coverage_file_->finish();
      const rv32::Coverage::Summary& s = coverage_->summary();
      stats["coverage"] = {{"file", coverage_path_}, {"files", s.files},         {"lines", s.lines},
                           {"lines_hit", s.lines_hit}, {"functions", s.functions}, {"functions_hit", s.functions_hit}};
    }
  } catch (const std::runtime_error& e) {
    throw UsageError(std::string(option) + ": " + e.what());
  }
}

void FirmwareViews::commit() {
  try {
    if (itrace_file_) itrace_file_->commit();
  } catch (const std::runtime_error& e) {
    throw UsageError(std::string("--itrace: ") + e.what());
  }
  try {
    if (coverage_file_) coverage_file_->commit();
  } catch (const std::runtime_error& e) {
    throw UsageError(std::string("--coverage: ") + e.what());
  }
}

}  // namespace lensvp::cli
