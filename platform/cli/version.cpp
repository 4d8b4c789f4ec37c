#include "cli/version.h"

#include <Eigen/Core>
#include <opencv2/core/version.hpp>
#include <systemc>
#include <tlm>

#include "lensvp_git_revision.h"

namespace lensvp::cli {

namespace {
#define LENSVP_STR2(x) #x
#define LENSVP_STR(x) LENSVP_STR2(x)
const char* const kEigen = LENSVP_STR(EIGEN_WORLD_VERSION) "." LENSVP_STR(EIGEN_MAJOR_VERSION) "." LENSVP_STR(EIGEN_MINOR_VERSION);
#ifdef __clang__
const char* const kCompiler = "clang " __clang_version__;
#else
const char* const kCompiler = "gcc " __VERSION__;
#endif
}  // namespace

nlohmann::json version_json() {
  return {{"lensvp", LENSVP_VERSION},   {"git", LENSVP_GIT_REVISION}, {"systemc", sc_core::sc_release()},
          {"tlm", tlm::tlm_release()}, {"opencv", CV_VERSION},       {"eigen", kEigen},
          {"compiler", kCompiler}};
}

std::string version_text() {
  return std::string("lensvp ") + LENSVP_VERSION + " (git " + LENSVP_GIT_REVISION + ")\nSystemC " +
         sc_core::sc_release() + ", TLM " + tlm::tlm_release() + ", OpenCV " + CV_VERSION + ", Eigen " + kEigen +
         ", built by " + kCompiler + " with C++17";
}

}  // namespace lensvp::cli
