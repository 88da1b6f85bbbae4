// The input the vehicle is believed to apply in a slot, when the C->A link
// decides which plan the actuator holds.
//
// The controller sends its whole plan U*_k every slot; the actuator applies,
// in slot k, element j of the freshest plan it has received, U*_{k-j}. With
// the paper's link (each packet lost with probability p, else delayed
// uniformly on {0, ..., D} slots, independently) U*_{k-i} has reached the
// actuator by slot k with probability
//   a_i = (1 - p) min(i + 1, D + 1) / (D + 1),
// and the freshest one is U*_{k-j} with probability
//   w_j = a_j prod_{i<j} (1 - a_i).
// At the nominal 20 dB and 10 ms (p = 3.7 %, D = 1) that is w = (0.48, 0.50,
// 0.02, ...): in half the slots the actuator applies U*_{k-1}[1], not the
// U*_k[0] the paper's EKF believes. Where consecutive plans agree this does
// not matter; where they do not (a detour that starts, a plan that turns
// the other way after a reading) the filter's heading drifts by the
// difference: 1.5 degrees for one slot at the yaw-rate limit, 5-6 degrees
// measured over a detour, and the position follows at speed.
//
// So the believed input is the mean of the candidates U*_{k-j}[j] under w,
// and their spread, sum_j w_j (u_j - mean)^2 per component, is input noise
// the filter adds for that slot: it knows when it does not know.
//
// Plain functions; no state.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "common/types.hpp"

namespace ugv {

/// w_0 .. w_{lags-1} above for loss probability `loss_probability` in [0, 1]
/// and delays uniform on {0, ..., max_delay_slots}; the mass of plans older
/// still (1 - sum) is added to the last. `lags` >= 1.
std::vector<double> actuationLagProbabilities(double loss_probability, int max_delay_slots, int lags);

struct ExpectedInput {
  Input mean;
  /// Variance of (v, omega) over the candidates.
  Eigen::Vector2d variance = Eigen::Vector2d::Zero();
};

/// The mean and spread of `candidates` (candidate j: the input applied if
/// the actuator holds the plan of j slots ago) under `probabilities`
/// (w_j, summing to 1); as many candidates as probabilities, at least one.
/// Candidates that all agree give exactly that input and zero variance.
ExpectedInput expectedInput(const std::vector<double>& probabilities, const std::vector<Input>& candidates);

}  // namespace ugv
