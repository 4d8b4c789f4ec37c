// How many warnings of one kind a model formats and reports before it only counts them: a
// storm of them (834,000 trap warnings) made a run 40 times slower and drowned what mattered.
// `lensvp run --max-warnings N` sets it to N, so that no model holds back what the user asked
// to see; 10 by default.  A model that held reports back says how many at the end of the run
// under kReportCountId, which the CLI always shows.
#pragma once

namespace lensvp::models {

constexpr int kDefaultReportsOfAKind = 10;
constexpr const char* kReportCountId = "lensvp/count";

inline int& reports_of_a_kind_limit() {
  static int limit = kDefaultReportsOfAKind;
  return limit;
}
inline int max_reports_of_a_kind() { return reports_of_a_kind_limit(); }
inline void set_max_reports_of_a_kind(int n) { reports_of_a_kind_limit() = n > 0 ? n : kDefaultReportsOfAKind; }

}  // namespace lensvp::models
