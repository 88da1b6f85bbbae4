// Space-time route guidance for the MPC: where to be over the next seconds.
//
// A 1 s MPC decides locally. Around a static obstacle it takes the shorter
// way round, even when a moving obstacle will close that way a few seconds
// later; then it can only back off and wait (the eight's static obstacle 1
// and moving obstacle 4: the robot goes over the top, meets the moving
// obstacle and falls 2 m behind). The route planner looks further ahead with
// a cheap model instead of a better solver: a point robot that moves at most
// the robot's V_max (InputLimits::max_speed), on a grid of grid_m centred on the robot, in steps of step_s, for
// look_ahead_s. Dynamic programming over that time-expanded grid finds the
// path that minimises the summed distance to the reference, plus
// terminal_weight_s times the distance left at the end, while every point
// keeps safety_radius + margin_m from each obstacle's predicted disc (a soft
// penalty, so there is always a route, also from inside a margin).
//
// The route is only planned while it matters: something moves (the
// reference or an obstacle), and an obstacle disc covers the reference
// within the look-ahead or the robot is off its reference; then every
// replan_every_slots; otherwise there is none and the MPC tracks
// the reference itself.
//
// As a TargetShaper it brings the route up to the slot and moves each node's
// target from the route's point straight towards the reference, as far as
// the obstacles' discs at the node's time let it (pulledTarget): the route
// picks the side and the timing, the pull removes the grid's coarseness,
// so the robot passes an obstacle close to its disc, where the reference
// is nearest, instead of on the grid's cells beyond it.
//
// Deterministic: no clock, no random draws. Owns the last route; copyable.
#pragma once

#include <optional>
#include <vector>

#include "common/reference.hpp"
#include "common/types.hpp"
#include "controller/mpc/guidance/segment_disc.hpp"
#include "controller/mpc/guidance/target_shaper.hpp"

namespace ugv {

struct RoutePlannerOptions {
  /// Turn route guidance on. Off leaves the MPC with its reference and the
  /// detour guide alone.
  bool enabled = true;
  /// How far the route looks ahead, seconds.
  double look_ahead_s = 6.0;
  /// Time step of the route, seconds. The robot may move max_speed * step_s
  /// per step, so at 1 m/s with grid_m = 0.1 a step reaches 3 cells in any
  /// direction.
  double step_s = 0.3;
  /// Grid spacing, metres.
  double grid_m = 0.1;
  /// Clearance kept beyond safety radius + obstacle radius, metres. It was
  /// 2 cm, room for the MPC's unicycle to follow a route drawn for a point;
  /// the obstacles the planner gets now carry the estimate's uncertainty
  /// margin (uncertainty_margin.hpp), and without the extra 2 cm the
  /// route hugs them closer: circle 11.15 -> 10.99 cm, eight 17.56 -> 17.19 cm
  /// (medians of seeds 21-24), true clearance unchanged.
  double margin_m = 0.0;
  /// Weight of the distance to the reference left at the end, seconds (as
  /// if it persisted that long).
  double terminal_weight_s = 2.0;
  /// Cost of one step inside a margin, metres of distance-to-reference.
  double margin_penalty_m = 1000.0;
  /// Slots between replans while a route is needed.
  int replan_every_slots = 10;
  /// The robot counts as off its reference beyond twice this distance
  /// (metres), which calls for a route; with pull_clearance_m < 0, node
  /// targets follow the route where it is more than this far from the
  /// reference, blending in up to twice this distance. About the grid
  /// spacing, so a route that runs along the reference does not move them.
  double deviation_m = 0.1;
  /// Node targets start at the route's point and move straight towards the
  /// reference until they come this close (metres) to an obstacle's disc
  /// (safety radius + obstacle radius + uncertainty margin, at the node's
  /// time). Negative: the route's point where it is more than deviation_m
  /// off the reference (routeTarget), as before. Seeds 21-40, median
  /// (worst) mean error and least true clearance: blend 17.00 (17.58) cm,
  /// 0.185 m on the eight and 10.99 (11.35) cm, 0.185 m on the circle;
  /// 0.04: 16.32 (16.72) cm, 0.201 m and 10.21 (10.97) cm, 0.194 m; 0.02:
  /// 16.05 (16.53) cm, 0.186 m and 10.00 (10.59) cm, 0.153 m (a 5 cm
  /// estimate error at a pass, which the nearer target no longer absorbs).
  /// That was before the estimator's later changes (late readings fused,
  /// expected actuation) made its covariance, and so the uncertainty
  /// margin, match its error. Chosen again on seeds 41-140 (21-40 first):
  /// 0.04: circle 9.64 (10.08) cm, 0.178 m, eight 15.49 (16.17) cm, 0.185 m;
  /// 0.02: 9.43 (9.83) cm, 0.180 m and 15.35 (15.95) cm, 0.180 m; 0:
  /// 9.36 (9.91) cm, 0.161 m and 15.32 (16.20) cm, 0.161 m.
  double pull_clearance_m = 0.02;

  /// How far the point robot moves in one step at `max_speed` (m/s), in cells.
  double reachCells(double max_speed) const { return max_speed * step_s / grid_m; }
  /// Steps of the look-ahead, at least 1.
  int steps() const;
  /// Cells a side of the square one plan works on: every cell the robot can
  /// reach at `max_speed` within the look-ahead, plus a border of one step.
  long gridSide(double max_speed) const;
};

/// A planned route: positions at start_time_s + n * step_s, n = 0..steps.
struct Route {
  double start_time_s = 0.0;
  double step_s = 0.3;
  std::vector<Pose> points;  ///< headings unused (0)

  /// Position at absolute time t, linear between points, held at the ends.
  Pose at(double t) const;
};

/// The point of the segment from `route_point` to `reference` closest to the
/// reference before the segment first enters one of `discs` (the reference
/// itself when none is in the way, the route's point when it lies inside
/// one); heading the reference's.
Pose pulledTarget(const Pose& route_point, const Pose& reference, const std::vector<GuideDisc>& discs);

class RoutePlanner final : public TargetShaper {
 public:
  /// The route's point robot moves at most limits.max_speed.
  RoutePlanner(const RoutePlannerOptions& options, const ReferenceTrajectory& reference,
               double safety_radius, const InputLimits& limits);

  void shape(const ShapingContext& context, std::vector<Pose>& node_targets) override;

  /// Brings the route up to slot k (time t_s) for the robot at `robot`,
  /// given the obstacles' states at t_s (predicted at constant velocity).
  /// Returns the route in force, or nothing when the reference needs none.
  const std::optional<Route>& update(Slot k, double t_s, const Pose& robot,
                                     const std::vector<Obstacle>& obstacles_now);

  /// The target for an MPC node at time t: the route's point where it leaves
  /// the reference's position by more than deviation_m, else `reference`.
  Pose routeTarget(double t, const Pose& reference) const;

  /// Routes planned so far (for metrics and tests).
  long replans() const { return replans_; }
  /// A route is in force (the last update kept or planned one).
  bool active() const { return route_.has_value(); }

 private:
  /// The route keeps its points this far from the obstacle's centre.
  double keepOutRadius(const Obstacle& o) const;
  bool needed(double t_s, const Pose& robot, const std::vector<Obstacle>& obstacles_now) const;
  Route plan(double t_s, const Pose& robot, const std::vector<Obstacle>& obstacles_now);
  /// plan()'s cost grids, the calling thread's (one set a thread, kept
  /// between plans and shared by every planner on it: allocating them
  /// afresh, about 1.4 MB, and faulting their pages in cost more than the
  /// search itself), sized for the options unless they are. Scratch only:
  /// every plan overwrites what it reads. Why not the planner's: the .cpp.
  struct Grids;
  Grids& grids() const;

  RoutePlannerOptions options_;
  ReferenceTrajectory reference_;
  double safety_radius_;
  double max_speed_;
  std::optional<Route> route_;
  Slot planned_at_ = 0;
  long replans_ = 0;
};

}  // namespace ugv
