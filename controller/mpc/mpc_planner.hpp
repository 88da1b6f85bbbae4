// The paper's MPC as a per-slot planner: returns the whole optimal input
// sequence U*_k for the current estimate, reference and obstacles. One slot
// is five stages, composed in plan() in this order:
//   1. target shaping (guidance/target_shaper.hpp): the route planner, the
//      detour guide, then the path guide move the node targets (the path
//      guide's rollout is a copy of this planner without it, run on a planner
//      thread and adopted at a slot fixed by rule: guideRollout);
//   2. problem building (problem_builder.hpp): reference at the nodes,
//      obstacle constraints with pruning and the inside-margin retreat;
//   3. warm start (warm_start.hpp): the best-scoring candidate seeds SQP;
//   4. solve (slsqp_solver.hpp): SLSQP with an evaluation cap and a polish pass;
//   5. plan selection (plan_selection.hpp): the solve if accepted, else the
//      fallback pool.
//
// Speed comes from shaping the problem, not weakening it: move blocking
// (K shooting intervals that grow along the horizon, default 5, 5, 10, 20,
// 20, 20, 20 slots for N = 100: fine where the plan is applied, coarse where
// it only has to look ahead, so SLSQP's dense O(n^3) work is on 35
// variables, not 500), pruned obstacle constraints, warm starts and an
// evaluation cap. Between nodes the robot and an obstacle close in by at
// most M_i Ts (V_max + v_obs); the config requires half of that to be less
// than safety_radius - robot_radius, so a plan whose nodes keep the safety
// radius cannot put the robot's body into an obstacle between them.
//
// Owns its previous plan (for warm starts and fallbacks) and its shapers'
// memory; copyable, and a copy continues independently.
#pragma once

#include <vector>

#include "common/reference.hpp"
#include "common/types.hpp"
#include "controller/deadline.hpp"
#include "controller/mpc/guidance/detour_guide.hpp"
#include "controller/mpc/guidance/path_guide.hpp"
#include "controller/mpc/guidance/route_planner.hpp"
#include "controller/mpc/mpc_options.hpp"

namespace ugv {

struct MpcPlan {
  MpcStatus status = MpcStatus::kFallbackStop;
  SlsqpStatus solver_status = SlsqpStatus::kFailed;
  std::vector<Input> slot_inputs;  ///< U*_k: N inputs, slot k .. k+N-1
  std::vector<Pose> node_states;   ///< predicted s at the K+1 nodes
  int evaluations = 0;
  int obstacle_constraints = 0;    ///< kept after pruning
  double cost = 0.0;
  double max_violation = 0.0;
  int route = 0;                   ///< as ControlDecision::route
  int guide_events = 0;            ///< as ControlDecision::guide
  double guide_work_ms = 0.0;      ///< as ControlDecision::guide_ms
  double guide_wait_ms = 0.0;      ///< as ControlDecision::guide_wait_ms
  std::vector<Pose> path_window;   ///< as ControlDecision::path_window
};

class MpcPlanner {
 public:
  MpcPlanner(const MpcOptions& options, const ReferenceTrajectory& reference);

  /// Plans from `estimate` at slot k. `obstacles_now` are the obstacles'
  /// states extrapolated to slot k; they are predicted at constant velocity
  /// over the horizon. With options.solver.max_time_ms set (real time), the
  /// whole call is to end within it: see the overload.
  MpcPlan plan(Slot k, const Pose& estimate, const std::vector<Obstacle>& obstacles_now) {
    return plan(k, estimate, obstacles_now, deadlineWithin(Deadline()));
  }

  /// The deadline of a plan starting now for a slot that must have decided
  /// by `slot_deadline` (none in lock-step): the earlier of that and
  /// options.solver.max_time_ms from now, if set.
  Deadline deadlineWithin(const Deadline& slot_deadline) const {
    return Deadline::earliest(Deadline::in(options_.solver.max_time_ms), slot_deadline);
  }

  /// As above, by `deadline`. Guidance and the warm start always run (they
  /// are cheap, and the fallback needs their problem); the solver gets what
  /// they left, its polish pass what its first pass left, and with nothing
  /// left the warm start is sent if it is feasible, else the fallback plan.
  MpcPlan plan(Slot k, const Pose& estimate, const std::vector<Obstacle>& obstacles_now, const Deadline& deadline);

  /// Stages 1 and 2: the problem plan() would solve (exposed for tests and
  /// benchmarks). Updates the route and the detour guide's remembered sides.
  MpcProblemData buildProblem(Slot k, const Pose& estimate, const std::vector<Obstacle>& obstacles_now);

  long fallbacks() const { return fallbacks_; }
  /// What the path guide did so far.
  const GuideCounts& guideCounts() const { return path_.counts(); }
  const MpcOptions& options() const { return options_; }

 private:
  /// Parking alignment (MpcProblemOptions::park_align_on_m) on the node targets.
  void alignForParking(const Pose& estimate, MpcProblemData& data);
  /// The path guide's rollout from this slot's state: a copy of this
  /// planner without the guide, which the planner thread runs (rollOut).
  PathGuide::RolloutFn guideRollout() const;
  /// Rolls this planner out noise-free from `start` at slot k, planning
  /// every `stride` slots.
  Rollout rollOut(Slot k, const Pose& start, const std::vector<Obstacle>& obstacles_now, int slots, int stride,
                  const PathGuide::EnoughFn& enough);

  MpcOptions options_;
  ReferenceTrajectory reference_;
  /// Makes `grid` the M_i in use (and node_offsets_ its nodes').
  void useGrid(const std::vector<int>& grid);

  std::vector<int> own_grid_;            ///< M_i without a path window in force
  std::vector<int> guided_grid_;         ///< M_i with one (plannedShootingGrid)
  std::vector<int> grid_;                ///< M_i in use this slot
  std::vector<int> node_offsets_;        ///< slots from k to node i (K+1)
  RoutePlanner route_;
  DetourGuide detour_;
  PathGuide path_;
  std::vector<Input> last_slot_inputs_;  ///< U*_{k-1}, empty before the first plan
  long fallbacks_ = 0;
  bool park_aligning_ = false;           ///< heading targets on the line to a resting goal
};

}  // namespace ugv
