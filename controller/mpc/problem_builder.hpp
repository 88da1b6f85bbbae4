// Problem building, the MPC's second stage: from the shaped node targets, the
// estimate and the obstacles to the MpcProblemData of one slot.
//
//   - the reference at the nodes, headings unwrapped into a continuous
//     sequence that starts within pi of the current heading (so squared
//     errors equal wrapped ones): referenceAtNodes, before target shaping;
//   - obstacle constraints, one per node and obstacle that can become active
//     (pruning: an obstacle's predicted disc farther than V_max t plus a
//     margin cannot be reached by node time t, and its constraint only costs
//     the solver work); from inside the margin (noise, a delayed obstacle
//     report) the retreat asked for is a quarter of what the unicycle can
//     reach from its heading, which stays feasible, instead of an instant
//     jump out, which would make every solve fail: obstacleConstraints.
// All of it happens before the warm starts are scored, so they are scored on
// the problem the solver gets.
#pragma once

#include <vector>

#include "common/reference.hpp"
#include "common/types.hpp"
#include "controller/mpc/mpc_options.hpp"
#include "controller/mpc/mpc_problem.hpp"

namespace ugv {

/// The reference poses at slot k's nodes (k + node_offsets[i]) and its
/// feed-forward inputs at the start of each interval; headings unwrapped to
/// begin within pi of `heading`.
void referenceAtNodes(const ReferenceTrajectory& reference, Slot k, double ts_s,
                      const std::vector<int>& node_offsets, double heading, std::vector<Pose>& states,
                      std::vector<Input>& inputs);

/// How far a unicycle at `s` can move away from `o` within t seconds at the
/// limits: it turns at full yaw rate until its forward or backward axis
/// points away from the obstacle (psi radians to go), driving at full speed
/// all the while:
///   P(t) = V/W (sin psi - sin(psi - W t))   for t <= psi / W,
///   P(t) = V/W sin psi + V (t - psi / W)     after.
/// With the axis already pointing away (psi = 0) that is V t; side-on
/// (psi = pi/2) only about V W t^2 / 2 at first: it must turn first.
double reachableRetreat(const Pose& s, const Obstacle& o, double t, const InputLimits& limits);

/// The kept node-obstacle constraints for the robot at `estimate`, nodes
/// 1..K at node_offsets (slots), obstacles at their states now predicted at
/// constant velocity; each keeps safety_radius + obstacle radius, or the
/// retreat above from inside it.
std::vector<NodeObstacleConstraint> obstacleConstraints(const Pose& estimate,
                                                        const std::vector<Obstacle>& obstacles_now,
                                                        const std::vector<int>& node_offsets,
                                                        const MpcProblemOptions& options,
                                                        const InputLimits& limits);

}  // namespace ugv
