// Warm starts, the MPC's third stage: the initial guess for SQP.
//
// SQP only finds a local optimum near its starting point, and a unicycle that
// faces an obstacle sitting on the straight line to its goal has a symmetric
// local optimum: stand still (the point-stabilisation deadlock). So each slot
// several candidate input sequences are rolled out through the exact dynamics
// and scored by the MPC cost plus a steep penalty on obstacle penetration; the
// best one seeds SQP:
//   - the previous optimal plan, shifted by one slot (the usual warm start),
//     or advanced past its first interval if that scores better (below);
//   - the reference feed-forward inputs;
//   - motion primitives: face the goal (or its opposite) and drive, and a
//     turn at a few yaw rates and speeds for the first half of the horizon,
//     then straight on. These break the symmetry, since a feasible detour to
//     either side scores better than standing still.
// The same candidates, scored the same way, are the fallback pool of plan
// selection (plan_selection.hpp), which has its own switch for the
// primitives. All of this is deterministic and costs a few dozen rollouts.
//
// Why the advanced shift: with move blocking, the shifted plan gives each
// interval the input of its first slot. A plan that stands (turns in place)
// for its first interval and drives after it is, one slot later, again a
// plan that stands for a whole interval; SQP from there keeps it, and the
// robot waits an interval's worth each slot, for as long as the loop
// lasts (0.2-0.5 s against the obstacle in the point run). Advancing the
// previous plan by its first interval instead drops the wait: the same way,
// started now. It is scored like every candidate, so it replaces the
// one-slot shift only where it is the better start, and only if it goes no
// deeper into an obstacle (SQP from a start inside a disc can find its
// linearised constraints inconsistent); it then has the shifted plan's
// preference over the other candidates.
#pragma once

#include <vector>

#include "controller/mpc/mpc_problem.hpp"

namespace ugv {

/// How candidates are scored, by the warm start and the fallback pool alike.
struct CandidateScoring {
  /// Penalty per squared metre of obstacle penetration.
  double penetration_penalty = 1e5;
  /// Another candidate replaces the shifted plan only if it scores this
  /// fraction better: near a symmetric obstacle, ways round either side
  /// score alike, and switching sides every slot leaves the robot dithering.
  double shifted_plan_preference = 0.2;
};

struct WarmStartOptions {
  /// Try motion primitives besides the shifted plan and the feed-forward.
  bool motion_primitives = true;
  /// Let the previous plan advanced past its first interval stand for the
  /// shifted plan where it scores better (file comment). Off: the one-slot
  /// shift only, the usual warm start.
  bool advanced_plan = true;
  CandidateScoring scoring;
};

/// U*_{k-1} (slot inputs) shifted by `shift_slots` slots onto the K
/// intervals of `interval_slots`: interval i takes the input of its first
/// slot (the previous plan's last beyond its end). Empty when `previous` is.
std::vector<Input> shiftedIntervalInputs(const std::vector<Input>& previous, const std::vector<int>& interval_slots,
                                         int shift_slots = 1);

/// A candidate's interval inputs with their rollout through the problem's
/// dynamics, so that a plan already rolled out to be chosen is not rolled
/// out again to be scored.
struct RolledOutPlan {
  std::vector<Input> inputs;  ///< one per interval; empty: no plan
  std::vector<double> z;      ///< problem.rollout(inputs); empty with inputs
};

/// `inputs` with their rollout (none when `inputs` is empty).
RolledOutPlan rolledOut(const MpcProblem& problem, std::vector<Input> inputs);

/// The shifted plan the warm start offers for U*_{k-1} = `previous`: the
/// one-slot shift, or, when options.advanced_plan, the shift by the first
/// interval's length if its rollout scores lower and penetrates the
/// obstacles no deeper. Empty when `previous` is.
RolledOutPlan shiftedPlan(const MpcProblem& problem, const std::vector<Input>& previous,
                          const WarmStartOptions& options);

/// U*_{k-1} shifted by one slot and ended stopped (the plan runs out), or
/// `horizon_slots` stops when there is none.
std::vector<Input> shiftedSlotInputs(const std::vector<Input>& previous, int horizon_slots);

/// The candidate input sequences (K inputs each), in a fixed order, within
/// data.limits: the shifted plan (when not empty), the feed-forward, then
/// the primitives when asked for.
std::vector<std::vector<Input>> candidateInputs(const MpcProblemData& data, const std::vector<Input>& shifted_plan,
                                                bool motion_primitives);

/// Cost of the rolled-out candidate plus the penetration penalty.
double scoreRollout(const MpcProblem& problem, const std::vector<double>& z, const CandidateScoring& scoring);

struct BestCandidate {
  std::vector<double> z;          ///< rollout of the best-scoring candidate
  bool is_shifted_plan = false;   ///< it is the shifted previous plan
  bool scored = false;            ///< some candidate had a finite score
};

/// The best-scoring candidate (first one wins ties; the shifted plan, when
/// given, is favoured by shifted_plan_preference). If no score is finite (a
/// non-finite state), the first candidate, unscored.
BestCandidate bestCandidate(const MpcProblem& problem, const RolledOutPlan& shifted_plan, bool motion_primitives,
                            const CandidateScoring& scoring);

/// The warm start: bestCandidate with the warm start's options.
inline BestCandidate bestWarmStart(const MpcProblem& problem, const RolledOutPlan& shifted_plan,
                                   const WarmStartOptions& options) {
  return bestCandidate(problem, shifted_plan, options.motion_primitives, options.scoring);
}

}  // namespace ugv
