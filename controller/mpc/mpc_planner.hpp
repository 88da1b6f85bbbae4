// The paper's MPC as a per-slot planner: builds the multiple-shooting problem
// from the current estimate, the reference and the obstacles, seeds it,
// solves it with SLSQP and returns the whole optimal input sequence U*_k.
//
// Speed comes from shaping the problem, not weakening it:
//   - move blocking: K shooting intervals that grow along the horizon
//     (default 5, 5, 10, 20, 20, 20, 20 slots for N = 100): fine where the
//     plan is applied, coarse where it only has to look ahead, so SLSQP's
//     dense O(n^3) work is on 35 variables, not 500;
//   - obstacle constraints that cannot become active within the horizon (the
//     obstacle's predicted disc is farther than V_max * t from the robot) are
//     dropped per node;
//   - warm starts from the shifted previous plan (see warm_start.hpp), and an
//     evaluation cap; a solve that fails or ends infeasible is replaced by the
//     best-scoring warm start, usually the shifted previous plan (counted as
//     a fallback). When the estimate has moved so that the old plan drives
//     into an obstacle, a candidate that backs away scores better: keeping
//     the old plan then would drive on into it.
// Node targets follow a space-time route where one is needed
// (route_planner.hpp); when an obstacle still stands between the robot and a
// node's target, the target is replaced by a detour waypoint (detour_guide.hpp).
// Between nodes the robot and an obstacle close in by at most
// M_i Ts (V_max + v_obs); the config requires half of that to be less than
// safety_radius - robot_radius, so a plan whose nodes keep the safety radius
// cannot put the robot's body into an obstacle between them.
//
// Owns its previous plan (for warm starts and fallbacks); copyable, and a copy
// continues independently.
#pragma once

#include <vector>

#include "common/reference.hpp"
#include "common/types.hpp"
#include "controller/mpc/guidance/detour_guide.hpp"
#include "controller/mpc/guidance/route_planner.hpp"
#include "controller/mpc/mpc_options.hpp"

namespace ugv {

enum class MpcStatus {
  kOptimal,          ///< SLSQP converged to a feasible point
  kAcceptedAtCap,    ///< stopped by a cap or round-off, but feasible: used as is
  kFallbackShifted,  ///< solve failed or infeasible: previous plan shifted by one
  kFallbackStop,     ///< failed with no previous plan and no scored warm start: stop
  /// Failed, and a warm-start candidate scored better than the shifted
  /// previous plan (lower cost plus obstacle penetration): that candidate.
  kFallbackWarmStart
};

const char* toString(MpcStatus status);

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
};

class MpcPlanner {
 public:
  MpcPlanner(const MpcOptions& options, const ReferenceTrajectory& reference);

  /// Plans from `estimate` at slot k. `obstacles_now` are the obstacles'
  /// states extrapolated to slot k; they are predicted at constant velocity
  /// over the horizon.
  MpcPlan plan(Slot k, const Pose& estimate, const std::vector<Obstacle>& obstacles_now);

  /// Builds the problem plan() would solve (exposed for tests and benchmarks).
  /// Updates the route and the detour guide's remembered sides.
  MpcProblemData buildProblem(Slot k, const Pose& estimate, const std::vector<Obstacle>& obstacles_now);

  long fallbacks() const { return fallbacks_; }
  const MpcOptions& options() const { return options_; }

 private:
  std::vector<Input> shiftedIntervalInputs() const;
  std::vector<Input> shiftedSlotInputs() const;

  MpcOptions options_;
  ReferenceTrajectory reference_;
  std::vector<int> grid_;                ///< M_i in use
  std::vector<int> node_offsets_;        ///< slots from k to node i (K+1)
  RoutePlanner route_;
  DetourGuide guide_;
  std::vector<Input> last_slot_inputs_;  ///< U*_{k-1}, empty before the first plan
  long fallbacks_ = 0;
};

}  // namespace ugv
