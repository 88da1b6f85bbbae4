// The beacon measurement model h(s) of the paper's Sec. "Mobile robot
// measurement model", shared by the sensor (which produces noisy readings) and
// the controller's EKF and compensator (which linearise and invert it), so that
// all of them evaluate exactly the same map.
//
// Header-only and dependent on common/ only, so the controller library can use
// it without linking the sensor library.
//
// The beacon sits at the origin. For a vehicle at (x, y):
//   r     = sqrt(x^2 + y^2)
//   alpha = atan2(y, x)
// The paper prints arctan(y / x); atan2 is the four-quadrant angle it means
// (arctan(y / x) cannot tell (1, 1) from (-1, -1)). The heading theta is not
// observed.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "common/angles.hpp"
#include "common/types.hpp"

namespace ugv {

/// Noiseless h(s). Total: at the beacon itself (r = 0) it returns range 0 and
/// bearing 0 (atan2(0, 0) = 0), never NaN. Bearing is in (-pi, pi].
inline RangeBearing beaconRangeBearing(const Pose& s) {
  return RangeBearing{std::hypot(s.x, s.y), wrapAngle(std::atan2(s.y, s.x))};
}

/// dh/ds at s, rows (range, bearing), columns (x, y, theta):
///   [ x/r     y/r    0 ]
///   [ -y/r^2  x/r^2  0 ]
/// h is not differentiable at r = 0 and the bearing row grows as 1/r, so
/// callers must gate on the range (the EKF does). At exactly r = 0 this
/// returns the zero matrix rather than dividing by zero.
inline Eigen::Matrix<double, 2, 3> beaconJacobian(const Pose& s) {
  Eigen::Matrix<double, 2, 3> c = Eigen::Matrix<double, 2, 3>::Zero();
  const double r = std::hypot(s.x, s.y);
  if (r == 0.0) return c;
  c(0, 0) = s.x / r;
  c(0, 1) = s.y / r;
  c(1, 0) = -s.y / (r * r);
  c(1, 1) = s.x / (r * r);
  return c;
}

/// Inverts a reading to a pose: x = r cos(alpha), y = r sin(alpha), with the
/// caller-supplied `heading` since the beacon does not observe it. Used by the
/// compensator and by baselines that act on raw measurements. A negative noisy
/// range inverts literally (to the point mirrored through the beacon).
inline Pose poseFromRangeBearing(const RangeBearing& z, double heading) {
  return Pose{z.range * std::cos(z.bearing), z.range * std::sin(z.bearing), heading};
}

}  // namespace ugv
