// The MPC's options, in one part per stage of MpcPlanner::plan (see
// mpc_planner.hpp): the problem it solves, the guidance that shapes its node
// targets, its warm starts, the solver, and the fallback when a solve fails.
// The input limits are the robot's (common/types.hpp), shared by every part.
//
// Plain aggregates with the paper's nominal values as defaults; the scenario
// loader maps the controller.mpc keys onto them (docs/configuration.md).
#pragma once

#include <vector>

#include "common/types.hpp"
#include "controller/mpc/guidance/detour_guide.hpp"
#include "controller/mpc/guidance/path_guide.hpp"
#include "controller/mpc/guidance/route_planner.hpp"
#include "controller/mpc/mpc_problem.hpp"
#include "controller/mpc/plan_selection.hpp"
#include "controller/mpc/slsqp_solver.hpp"
#include "controller/mpc/warm_start.hpp"

namespace ugv {

/// What is solved each slot: horizon, grid, weights and the obstacle rules.
struct MpcProblemOptions {
  double ts_s = 0.01;
  /// N: look-ahead in slots. Paper: 100 (1 s).
  int horizon_slots = 100;
  /// M_i: slots per shooting interval (input held), summing to horizon_slots.
  /// Empty: defaultShootingGrid(horizon_slots).
  std::vector<int> interval_slots;
  MpcWeights weights;
  /// Distance kept from an obstacle's edge, robot radius included. Paper: 0.54 m.
  double safety_radius = 0.54;
  /// Extra distance before an unreachable obstacle constraint is dropped (m).
  double obstacle_prune_margin_m = 0.25;
  /// Position error (m) at which a node's heading weight is halved: the
  /// weight is divided by 1 + (e / this)^2, e taken from the warm start.
  /// Far from its reference the robot should close the distance first; a
  /// full heading weight there makes it align early and park beside the
  /// goal (a unicycle cannot move sideways). Applies only where the
  /// reference is at rest (zero feed-forward); 0 keeps the weights fixed.
  double heading_relief_distance_m = 0.005;
  /// Parking alignment at a resting goal. A unicycle stopped beside its goal
  /// cannot remove the offset without turning towards it, and within the
  /// horizon the turn costs more than the offset (standing still is a
  /// stationary point of the cost). So when the estimate, nearly stopped
  /// (last |v| below park_align_max_speed_mps), lies more than
  /// park_align_on_m but less than park_align_range_m from a resting goal,
  /// every node's heading target becomes the line to the goal (facing it or
  /// backing onto it, whichever is nearer the present heading) until the
  /// estimate comes within park_align_off_m; then the goal's heading again,
  /// which the robot turns to on the spot. 0 turns it off.
  /// 4 mm, not the 1 cm of the criterion: the robot parks where its estimate
  /// says the goal is, and at rest the estimate is a few millimetres off the
  /// truth (2.4 mm in range, 2.1 mm across, one sigma), so an offset left
  /// just inside 1 cm parked the robot 1.01-1.29 cm off on 5 of 360 held-out
  /// seeds. The price is more late alignments (heading at rest, design.md).
  double park_align_on_m = 0.004;
  double park_align_off_m = 0.002;
  double park_align_range_m = 0.05;
  double park_align_max_speed_mps = 0.05;
};

/// Where the node targets lead: the route and the detour guide, each with
/// its own `enabled` switch.
struct MpcGuidanceOptions {
  /// A longer, coarser look-ahead that picks the way past obstacles,
  /// moving ones included (see route_planner.hpp).
  RoutePlannerOptions route;
  /// Waypoints around obstacles that block the way to the reference (see detour_guide.hpp).
  DetourGuideOptions detour;
  /// The unicycle's optimised path past the next obstacle (see path_guide.hpp).
  PathGuideOptions path;
};

struct MpcOptions {
  /// |v| <= V_max, |omega| <= W_max for every part below.
  InputLimits limits;
  MpcProblemOptions problem;
  MpcGuidanceOptions guidance;
  WarmStartOptions warm_start;
  /// Evaluation cap, tolerances, the polish pass, the wall-clock cap (real time only).
  SlsqpOptions solver;
  /// The pool a failed solve falls back on.
  FallbackOptions fallback;
};

/// The intervals of `pattern` from the horizon's start, its last one
/// repeated until horizon_slots are covered, the last interval shortened to
/// end exactly there: {5, 10} over 30 slots is 5, 10, 10, 5. Empty for an
/// empty pattern. Throws std::invalid_argument for an entry below 1.
std::vector<int> shootingGridFrom(const std::vector<int>& pattern, int horizon_slots);

/// The default intervals for a horizon: shootingGridFrom({5, 5, 10, 20}).
std::vector<int> defaultShootingGrid(int horizon_slots);

/// The MPC's own intervals: problem.interval_slots (defaultShootingGrid
/// when empty).
std::vector<int> ownShootingGrid(const MpcOptions& options);

/// The intervals the planner solves over while the path guide guides:
/// guidance.path.interval_slots while the guide is on and sets them, else
/// ownShootingGrid. With guidance.path.interval_slots_in_windows_only, only
/// the slots with a window in force use them.
std::vector<int> plannedShootingGrid(const MpcOptions& options);

}  // namespace ugv
