// One multiple-shooting interval: M Euler slots with the input held (move
// blocking). Exact for the plant's own discretisation, so a plan that meets the
// dynamics constraints is exactly what the plant does without disturbance.
//
// With h = Ts and theta_m = theta + m h omega (m = 0..M-1):
//   x' = x + h v sum cos(theta_m),  y' = y + h v sum sin(theta_m),
//   theta' = theta + M h omega.
#pragma once

#include <Eigen/Core>

#include "common/types.hpp"

namespace ugv {

struct IntervalStep {
  Pose end;                                   ///< state after M slots
  Eigen::Matrix3d d_state;                    ///< d end / d start
  Eigen::Matrix<double, 3, 2> d_input;        ///< d end / d (v, omega)
};

/// Integrates `slots` Euler steps of length ts with input u held, with Jacobians.
IntervalStep integrateInterval(const Pose& start, const Input& u, double ts, int slots);

}  // namespace ugv
