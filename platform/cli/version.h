// What built this lensvp: its version, the git revision of the sources, and the libraries'
// versions (lensvp --version; "version" in every --stats file).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace lensvp::cli {

// Two lines: "lensvp 0.1.0 (git 1a2b3c4d5e6f)" and the libraries.
std::string version_text();
// {"lensvp", "git", "systemc", "tlm", "opencv", "eigen", "compiler"}
nlohmann::json version_json();

}  // namespace lensvp::cli
