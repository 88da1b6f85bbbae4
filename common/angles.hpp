// Angle helpers. Every heading error in the project goes through wrapAngle so
// that "wrapped" means the same thing in the EKF, the MPC and the metrics.
#pragma once

#include <cmath>

namespace ugv {

inline constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle to (-pi, pi]. Finite input gives finite output.
inline double wrapAngle(double angle) {
  double wrapped = std::remainder(angle, 2.0 * kPi);  // in [-pi, pi]
  if (wrapped <= -kPi) wrapped += 2.0 * kPi;
  return wrapped;
}

inline double degToRad(double deg) { return deg * kPi / 180.0; }
inline double radToDeg(double rad) { return rad * 180.0 / kPi; }

}  // namespace ugv
