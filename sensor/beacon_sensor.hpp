// The sensing beacon at the origin: noisy range/bearing readings of the vehicle,
// z_k = h(s_k) + n with n_r ~ N(0, sigma_r^2), n_alpha ~ N(0, sigma_alpha^2).
//
// The noiseless model h, its Jacobian and its inverse live in
// common/beacon_model.hpp (included here) so the EKF shares them.
//
// Randomness comes only from the stream "sensor.noise" of the run seed; both
// components are drawn every call even when a sigma is zero.
//
// Value semantics: a copy continues the same noise sequence independently.
#pragma once

#include <cstdint>

#include "common/random_streams.hpp"
#include "common/types.hpp"
#include "common/beacon_model.hpp"

namespace ugv {

struct BeaconSensorOptions {
  /// sigma_r of the additive range noise, metres; must be >= 0.
  double range_noise_std = 0.1;
  /// sigma_alpha of the additive bearing noise, radians (2 deg); must be >= 0.
  double bearing_noise_std = 0.0349;
};

class BeaconSensor {
 public:
  /// Throws std::invalid_argument if a noise std is negative or not finite.
  BeaconSensor(const BeaconSensorOptions& options, std::uint64_t run_seed);

  /// One noisy reading of the vehicle at `pose`. The bearing is wrapped to
  /// (-pi, pi] after the noise is added; the range is not clipped and may be
  /// negative. Finite for every finite pose, including the beacon itself.
  RangeBearing measure(const Pose& pose);

 private:
  BeaconSensorOptions options_;
  RandomStream noise_;
};

}  // namespace ugv
