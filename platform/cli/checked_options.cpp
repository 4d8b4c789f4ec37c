#include "cli/checked_options.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace lensvp::cli {

namespace {

std::string quote(const std::string& s) { return "'" + s + "'"; }

std::string number_str(double v) {
  std::ostringstream s;
  s.precision(15);
  s << v;
  return s.str();
}

// What a numeric value must be, for the option's type: "" when it is, else why not.
std::string number_problem(const std::string& text, bool integer, const std::string& allowed) {
  const std::string tail = allowed.empty() ? "" : "; allowed: " + allowed;
  double v = 0;
  if (text.empty()) return "empty value" + (allowed.empty() ? std::string("; give a number") : tail);
  if (!parse_finite(text, v)) {
    // (a number written outside the double range, 1e999, is as infinite as 'inf')
    char* end = nullptr;
    std::strtod(text.c_str(), &end);
    const bool numeric = end && *end == '\0' && end != text.c_str();
    return quote(text) + (numeric ? " is not a finite number" : " is not a number") + tail;
  }
  if (integer) {
    if (v != std::floor(v)) return quote(text) + " is not an integer" + tail;
    if (std::fabs(v) > 2147483647.0) return quote(text) + " is out of range" + tail;
    // CLI11 converts with std::stoll-like parsing: no exponents or fractions for integers
    if (text.find_first_not_of("+-0123456789") != std::string::npos) return quote(text) + " is not an integer" + tail;
  }
  return "";
}

}  // namespace

bool parse_finite(const std::string& text, double& value) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (!end || *end != '\0' || end == text.c_str() || !std::isfinite(v)) return false;
  if (errno == ERANGE && std::fabs(v) > 1) return false;  // overflow (underflow to ~0 is a number)
  value = v;
  return true;
}

CLI::Validator range(double lo, double hi) {
  const std::string allowed = number_str(lo) + ".." + number_str(hi);
  return CLI::Validator(
      [lo, hi, allowed](std::string& text) -> std::string {
        double v = 0;
        if (!parse_finite(text, v)) return number_problem(text, false, allowed);
        if (v < lo || v > hi) return quote(text) + " is out of range; allowed: " + allowed;
        return "";
      },
      allowed, "lensvp-range");
}

CLI::Validator one_of(std::vector<std::string> allowed) {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : " | ") + a;
  return CLI::Validator(
      [allowed, list](std::string& text) -> std::string {
        for (const auto& a : allowed)
          if (text == a) return "";
        return quote(text) + " is not one of " + list;
      },
      list, "lensvp-one-of");
}

void harden_options(CLI::App& app) {
  for (CLI::Option* opt : app.get_options([](CLI::Option*) { return true; })) {
    if (opt->get_items_expected_max() == 0) continue;  // a flag
    const bool may_be_empty = opt->get_expected_min() == 0;  // --firmware [FILE]
    const std::string type = opt->get_type_name();
    const bool numeric = type.rfind("FLOAT", 0) == 0 || type.rfind("INT", 0) == 0 || type.rfind("UINT", 0) == 0 ||
                         type.rfind("NUMBER", 0) == 0;
    const bool integer = type.rfind("INT", 0) == 0 || type.rfind("UINT", 0) == 0;
    // What the option's own validators allow, for the message.
    std::vector<CLI::Validator> own;
    for (int i = 0;; ++i) {
      try {
        own.push_back(*opt->get_validator(i));
      } catch (const CLI::OptionNotFound&) {
        break;
      }
    }
    std::string allowed;
    for (const auto& v : own)
      if (v.get_name().rfind("lensvp-", 0) == 0) allowed = v.get_description();
    if (allowed.empty() && numeric) allowed = integer ? "an integer" : "a finite number";
    CLI::Validator first(
        [numeric, integer, allowed, may_be_empty](std::string& text) -> std::string {
          if (text.empty() && may_be_empty) return "";
          if (numeric) return number_problem(text, integer, allowed);
          if (text.empty()) return "empty value" + (allowed.empty() ? std::string("; give a value") : "; allowed: " + allowed);
          return "";
        },
        "", "lensvp-value");
    // In front of the option's own checks (CLI::Range would let NaN through, and quote
    // "abc" its own way): append one slot, shift, put this first.
    opt->check(first);
    for (std::size_t i = own.size(); i > 0; --i) *opt->get_validator(int(i)) = own[i - 1];
    *opt->get_validator(0) = first;
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) harden_options(*sub);
}

}  // namespace lensvp::cli
