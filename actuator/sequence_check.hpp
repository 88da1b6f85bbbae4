// Content validation of a planned control sequence, shared by the actuator
// (which must never apply a malformed packet) and the controller's state
// estimator (which must never predict with one). Header-only, common/ only.
#pragma once

#include <cmath>

#include "common/types.hpp"

namespace ugv {

/// Both components finite.
inline bool isFiniteInput(const Input& u) { return std::isfinite(u.v) && std::isfinite(u.omega); }

/// A sequence is valid when it has at least one input and all are finite.
inline bool isValidControlSequence(const ControlSequence& sequence) {
  if (sequence.inputs.empty()) return false;
  for (const Input& u : sequence.inputs) {
    if (!isFiniteInput(u)) return false;
  }
  return true;
}

}  // namespace ugv
