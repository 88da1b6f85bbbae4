// Plain value types shared by every process: poses, inputs and obstacles.
//
// All types here are small aggregates with value semantics: copy freely,
// no ownership, no invariants beyond those documented per field.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "common/angles.hpp"

namespace ugv {

/// Discrete time index. Slot k covers [k*Ts, (k+1)*Ts).
using Slot = std::int64_t;

/// Planar pose of the vehicle: position in metres, heading in radians.
struct Pose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// Unicycle input: forward speed v (m/s) and yaw rate omega (rad/s).
struct Input {
  double v = 0.0;
  double omega = 0.0;
};

/// The robot's input bounds, |v| <= max_speed and |omega| <= max_yaw_rate:
/// the one source for every component that plans, clamps or checks inputs
/// (MPC problem, warm starts, solver bounds, PID, LQR, route planner, the
/// actuator's check). The scenario loader fills it once from
/// robot.max_speed_mps and robot.max_yaw_rate_dps. Paper: 1 m/s, 140 deg/s.
struct InputLimits {
  double max_speed = 1.0;                  ///< V_max, m/s, > 0
  double max_yaw_rate = degToRad(140.0);   ///< Omega_max, rad/s, > 0

  /// u with each component clamped into its bound.
  Input clamp(const Input& u) const {
    return Input{std::clamp(u.v, -max_speed, max_speed), std::clamp(u.omega, -max_yaw_rate, max_yaw_rate)};
  }
  /// Both components within their bounds (a NaN is not).
  bool admits(const Input& u) const { return std::abs(u.v) <= max_speed && std::abs(u.omega) <= max_yaw_rate; }
};

/// Range/bearing measurement of the beacon at the origin.
struct RangeBearing {
  double range = 0.0;    ///< metres; may be negative after additive noise
  double bearing = 0.0;  ///< radians, wrapped to (-pi, pi]
};

/// A circular obstacle moving at constant heading and speed (speed 0 for a
/// static one). The state is given at some reference slot; see
/// `predictObstacle` for its position at a later time.
struct Obstacle {
  std::int32_t id = 0;
  double x = 0.0;
  double y = 0.0;
  double heading = 0.0;  ///< radians
  double speed = 0.0;    ///< m/s, >= 0
  double radius = 0.0;   ///< metres, > 0
};

/// A planned input sequence as the controller sends it to the actuator:
/// inputs[i] is meant for slot generation_slot + i.
struct ControlSequence {
  Slot generation_slot = 0;
  std::vector<Input> inputs;
};

/// What the sensor sends each slot: the beacon reading of the vehicle and the
/// observed states of all obstacles, both for slot `generation_slot`.
struct SensorReading {
  Slot generation_slot = 0;
  RangeBearing measurement;
  std::vector<Obstacle> obstacles;
};

}  // namespace ugv
