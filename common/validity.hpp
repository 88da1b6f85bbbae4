// Content validation of what crosses a link, shared by every role that must
// never act on a malformed packet: the actuator (control sequences), the
// controller's station and state estimator (readings, sequences) and the
// distributed processes' packet checks. Header-only, common/ only.
#pragma once

#include <algorithm>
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

/// Valid as above, and every input within the robot's `limits`: a plant
/// must never be handed a command it cannot execute.
inline bool isValidControlSequence(const ControlSequence& sequence, const InputLimits& limits) {
  return isValidControlSequence(sequence) &&
         std::all_of(sequence.inputs.begin(), sequence.inputs.end(), [&](const Input& u) { return limits.admits(u); });
}

/// A reading is valid when every value is finite and every obstacle has
/// radius > 0 and speed >= 0.
inline bool isValidReading(const SensorReading& reading) {
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(reading.measurement.range) || !finite(reading.measurement.bearing)) return false;
  for (const Obstacle& o : reading.obstacles) {
    if (!finite(o.x) || !finite(o.y) || !finite(o.heading) || !finite(o.speed) || !finite(o.radius) ||
        o.radius <= 0.0 || o.speed < 0.0) {
      return false;
    }
  }
  return true;
}

}  // namespace ugv
