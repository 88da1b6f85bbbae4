// The unicycle model discretised by forward Euler, shared by the plant (truth),
// the EKF (prediction) and the MPC (dynamics constraints), so that all three
// integrate exactly the same map s_{k+1} = f(s_k, u_k).
#pragma once

#include <Eigen/Core>

#include "common/types.hpp"

namespace ugv {

/// One Euler step of length ts seconds:
///   x' = x + ts v cos(theta), y' = y + ts v sin(theta), theta' = theta + ts omega.
/// theta is not wrapped, so a heading history stays continuous.
inline Pose stepUnicycle(const Pose& s, const Input& u, double ts) {
  return Pose{s.x + ts * u.v * std::cos(s.theta), s.y + ts * u.v * std::sin(s.theta),
              s.theta + ts * u.omega};
}

/// df/ds at (s, u): the EKF's A matrix.
inline Eigen::Matrix3d unicycleStateJacobian(const Pose& s, const Input& u, double ts) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  a(0, 2) = -ts * u.v * std::sin(s.theta);
  a(1, 2) = ts * u.v * std::cos(s.theta);
  return a;
}

/// df/du at s (equal to df/dd, since disturbances add to the input): the EKF's B.
inline Eigen::Matrix<double, 3, 2> unicycleInputJacobian(const Pose& s, double ts) {
  Eigen::Matrix<double, 3, 2> b = Eigen::Matrix<double, 3, 2>::Zero();
  b(0, 0) = ts * std::cos(s.theta);
  b(1, 0) = ts * std::sin(s.theta);
  b(2, 1) = ts;
  return b;
}

}  // namespace ugv
