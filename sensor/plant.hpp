// The true vehicle: the disturbed unicycle of the paper's Eq. (dynamic_disturbance).
//
// Each slot the actuator's input u_k is disturbed by additive Gaussian noise
// (skidding, slippage), u_bar = u + d with d_v ~ N(0, sigma_v^2) and
// d_omega ~ N(0, sigma_omega^2), and the pose advances by one Euler step of
// common/unicycle.hpp, the same map the EKF and the MPC use.
//
// Randomness comes only from the stream "plant.disturbance" of the run seed;
// both components are drawn every step even when a sigma is zero, so turning
// one noise off never shifts the other.
//
// Value semantics: a copy continues the same trajectory and noise sequence
// independently of the original.
#pragma once

#include <cstdint>

#include "common/random_streams.hpp"
#include "common/types.hpp"

namespace ugv {

struct PlantOptions {
  /// Sampling time Delta T in seconds; must be > 0.
  double ts_s = 0.01;
  /// Pose at slot 0; theta is wrapped to (-pi, pi] on construction.
  Pose initial_pose;
  /// sigma_v of the speed disturbance d_v, m/s; must be >= 0.
  double input_speed_noise_std = 0.005;
  /// sigma_omega of the yaw-rate disturbance d_omega, rad/s (2 deg/s); >= 0.
  double input_yaw_rate_noise_std = 0.0349;
};

class Plant {
 public:
  /// Throws std::invalid_argument if ts_s <= 0, a noise std is negative, or
  /// any option is not finite.
  Plant(const PlantOptions& options, std::uint64_t run_seed);

  /// True pose at the current slot. theta is wrapped to (-pi, pi].
  const Pose& pose() const { return pose_; }

  /// The current slot k: pose() is s_k. Starts at 0.
  Slot slot() const { return slot_; }

  const PlantOptions& options() const { return options_; }

  /// Applies `applied` during the current slot: disturbs it, integrates one
  /// Euler step from s_k to s_{k+1}, advances the slot and returns the
  /// disturbed input u_bar_k that actually drove the vehicle.
  Input step(const Input& applied);

 private:
  PlantOptions options_;
  RandomStream disturbance_;
  Pose pose_;
  Slot slot_ = 0;
};

}  // namespace ugv
