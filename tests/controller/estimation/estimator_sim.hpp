// A seeded truth simulation for the EKF and estimator tests: the disturbed
// unicycle and the noisy beacon, built from the same header-only models the
// plant and sensor use (the controller test binary does not link ugv_sensor).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "common/angles.hpp"
#include "common/random_streams.hpp"
#include "common/unicycle.hpp"
#include "common/beacon_model.hpp"

namespace ugv::testing {

struct TruthNoise {
  double speed_std = 0.0;
  double yaw_rate_std = 0.0;
  double range_std = 0.0;
  double bearing_std = 0.0;
};

struct TruthRun {
  std::vector<Input> commanded;            ///< [k]: input commanded during slot k
  std::vector<Pose> poses;                 ///< [k]: true s_k, k = 0..slots
  std::vector<RangeBearing> measurements;  ///< [k]: z_k of s_k
};

inline TruthRun simulateTruth(const Pose& s0, const std::function<Input(Slot)>& command, int slots,
                              double ts, const TruthNoise& noise, std::uint64_t seed) {
  RandomStream disturbance(seed, "plant.disturbance");
  RandomStream sensor(seed, "sensor.noise");
  TruthRun run;
  Pose s = s0;
  for (Slot k = 0; k <= slots; ++k) {
    run.poses.push_back(s);
    const RangeBearing clean = beaconRangeBearing(s);
    const double n_r = sensor.gaussian(noise.range_std);
    const double n_a = sensor.gaussian(noise.bearing_std);
    run.measurements.push_back(RangeBearing{clean.range + n_r, wrapAngle(clean.bearing + n_a)});
    if (k == slots) break;
    const Input u = command(k);
    run.commanded.push_back(u);
    const double d_v = disturbance.gaussian(noise.speed_std);
    const double d_w = disturbance.gaussian(noise.yaw_rate_std);
    s = stepUnicycle(s, Input{u.v + d_v, u.omega + d_w}, ts);
    s.theta = wrapAngle(s.theta);
  }
  return run;
}

}  // namespace ugv::testing
