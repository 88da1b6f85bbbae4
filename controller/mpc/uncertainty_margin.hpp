// Obstacle constraints that hold for the robot, not only for its estimate.
//
// The MPC keeps the safety radius from each obstacle around the estimated
// position p_hat, but the robot is at p = p_hat + e, e ~ N(0, P) with P the
// EKF's 2x2 position covariance. Along the unit vector u from the obstacle to
// the robot the true distance is short of the estimated one by u^T e, whose
// standard deviation is sigma_u = sqrt(u^T P u). Keeping the safety radius
// plus k sigma_u around the estimate keeps the full safety radius in truth
// with probability Phi(k) per pass (one-sided Gaussian tail):
//   k = 2: 97.7 %, and the true distance falls 5 cm short of it (the gap
//   between the 0.20 m band of the scenarios and a 0.15 m clearance) only
//   when u^T e > 2 sigma_u + 5 cm, beyond 4 sigma for sigma_u <= 2.5 cm,
//   the filter's figure in motion away from the beacon (1.5-2 cm RMSE).
// The margin is capped (max_margin_m): while the filter is still uncertain
// (near the beacon, after a run of lost readings) an uncapped 2 sigma of
// 10 cm or more would close passages the robot needs, and the cap bounds the
// tracking error a margin can cost.
//
// A margin never puts the estimate inside an obstacle's inflated disc: it is
// at most the estimate's present distance beyond the safety radius. The
// robot then may not come closer than it is while the filter is uncertain
// (at the start, the prior's 5 cm), instead of finding itself inside a disc
// it cannot leave at once, which made every solve fail and the fallback
// drive on towards the obstacle.
//
// The margin inflates each obstacle's radius before the planner sees it, so
// the MPC's constraints, the route planner and the detour guide all keep
// the same, larger distance. The direction u is taken at the current
// estimate and the covariance is the current one: over a 1 s horizon the
// readings keep P about constant, and the constraint that binds is the
// nearest node's.
//
// Plain functions of their arguments; no state.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "common/types.hpp"

namespace ugv {

struct UncertaintyMarginOptions {
  /// Off: obstacles are kept at the safety radius from the estimate (the paper).
  bool enabled = true;
  /// k: standard deviations of the position error along the obstacle
  /// direction added to the safety radius; >= 0. See the file comment for 2.
  double sigmas = 2.0;
  /// Largest margin added, metres; >= 0.
  double max_margin_m = 0.10;
};

/// The extra distance (m) to keep from the obstacle centred at `obstacle`
/// whose edge is to be kept `keep_out_m` (safety radius + obstacle radius)
/// from an estimate at `estimate` with position covariance
/// `position_covariance` (x, y block of the EKF's P):
///   min(max_margin_m, k sqrt(u^T P u), max(0, |estimate - obstacle| - keep_out_m)),
/// u the unit vector from the obstacle to the estimate. 0 when disabled or
/// when the estimate is not outside the disc of radius keep_out_m.
double uncertaintyMargin(const Eigen::Matrix2d& position_covariance, const Eigen::Vector2d& estimate,
                         const Eigen::Vector2d& obstacle, double keep_out_m,
                         const UncertaintyMarginOptions& options);

/// `obstacles` with each radius grown by its uncertaintyMargin, the safety
/// radius `safety_radius_m` kept from each edge.
std::vector<Obstacle> inflateByUncertainty(const std::vector<Obstacle>& obstacles, const Pose& estimate,
                                           const Eigen::Matrix2d& position_covariance, double safety_radius_m,
                                           const UncertaintyMarginOptions& options);

}  // namespace ugv
