// `lensvp run`'s views of the rv32 firmware inside a run: --itrace FILE (every retired
// instruction within --trace-window, rv32::InstructionTrace) and --coverage FILE.info (per-pc
// execution counts as lcov source-line coverage, rv32::Coverage).  Both hang on the core's
// on_retire hook, set only when one of them is asked for.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "fileio/safe_file.h"
#include "rv32_cpu/coverage.h"
#include "rv32_cpu/instruction_trace.h"

namespace lensvp::platform {
struct CpuProbes;
}

namespace lensvp::cli {

class FirmwareViews {
 public:
  // itrace / coverage: the files ("" none).  std::invalid_argument (as a UsageError) when the
  // board has no rv32 core, or coverage has no addr2line.
  FirmwareViews(const std::string& itrace, const std::string& coverage);
  // t0_us..t1_us: the instruction trace's window; max_bytes: its cap.
  void attach(const platform::CpuProbes& cpu, double t0_us, double t1_us, std::uint64_t max_bytes);
  // Writes the coverage, closes the trace (not yet in place): then commit() renames both.
  void finish(nlohmann::json& traces, nlohmann::json& stats);
  void commit();

 private:
  std::string itrace_path_, coverage_path_, addr2line_;
  std::unique_ptr<fileio::OutputFile> itrace_file_, coverage_file_;
  std::unique_ptr<rv32::InstructionTrace> itrace_;
  std::unique_ptr<rv32::Coverage> coverage_;
  const rv32::ElfImage* image_ = nullptr;
};

}  // namespace lensvp::cli
