// Option values checked as lensvp checks them: one line quoting what was written and saying
// what is allowed.  range() / one_of() replace CLI::Range / CLI::IsMember; harden_options()
// gives every option of every sub-command (those added later too) the checks every value
// needs: not empty, and for a numeric option a finite number (an integer for an integer
// option) — NaN and infinities pass a range check, so they are refused first.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace lensvp::cli {

// A number in [lo, hi] (integers: an integer option's values are checked as integers by
// harden_options first).  Message: "'5000' is out of range; allowed 1..1000".
CLI::Validator range(double lo, double hi);
// One of the words (or numbers) given.  Message: "'abc' is not one of 50 | 60".
CLI::Validator one_of(std::vector<std::string> allowed);

// Strict number parsing for values read outside CLI11 (X,Y pairs, files): the whole text a
// finite number; false otherwise.
bool parse_finite(const std::string& text, double& value);

// Puts the checks above in front of each option's own validators, for the whole app.
// Call after every sub-command is added.
void harden_options(CLI::App& app);

}  // namespace lensvp::cli
