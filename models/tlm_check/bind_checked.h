// Binds an initiator socket to a target socket — directly, or, in a checked build
// (cmake -DLENSVP_TLM_CHECK=ON), through a TlmChecker named `name` that the caller keeps in
// `checkers`.  The default build pays nothing: no module, no extra call on the path.
#pragma once

#include <memory>
#include <vector>

#include "tlm_check/tlm_checker.h"

#ifndef LENSVP_TLM_CHECK
#define LENSVP_TLM_CHECK 0
#endif

namespace lensvp::models {

using TlmCheckers = std::vector<std::unique_ptr<TlmChecker>>;

constexpr bool tlm_checked_build() { return LENSVP_TLM_CHECK != 0; }

template <class InitiatorSocket, class TargetSocket>
void bind_checked(InitiatorSocket& initiator, TargetSocket& target, TlmCheckers& checkers, const char* name) {
  if constexpr (tlm_checked_build()) {
    checkers.push_back(std::make_unique<TlmChecker>(name));
    initiator.bind(checkers.back()->in);
    checkers.back()->out.bind(target);
  } else {
    (void)checkers;
    (void)name;
    initiator.bind(target);
  }
}

}  // namespace lensvp::models
