#include "run_trace/series.h"

#include <cmath>
#include <iomanip>
#include <stdexcept>

namespace lensvp::trace {

CsvTable::CsvTable(const std::string& path, const std::vector<std::string>& columns)
    : path_(path), file_(path), out_(file_.stream()), columns_(columns.size()) {
  out_ << std::setprecision(10);
  for (std::size_t i = 0; i < columns.size(); ++i) out_ << (i ? "," : "") << columns[i];
  out_ << "\n";
}

void CsvTable::sep() {
  if (in_row_ >= columns_) throw std::logic_error(path_ + ": more cells than columns");
  if (in_row_++) out_ << ",";
}

CsvTable& CsvTable::cell(double v) {
  sep();
  if (std::isfinite(v)) out_ << v;
  return *this;
}

CsvTable& CsvTable::cell(std::int64_t v) {
  sep();
  out_ << v;
  return *this;
}

CsvTable& CsvTable::cell(const std::string& v) {
  sep();
  out_ << v;
  return *this;
}

CsvTable& CsvTable::empty() {
  sep();
  return *this;
}

void CsvTable::end_row() {
  if (in_row_ != columns_) throw std::logic_error(path_ + ": a row with fewer cells than columns");
  out_ << "\n";
  in_row_ = 0;
  ++rows_;
}

}  // namespace lensvp::trace
