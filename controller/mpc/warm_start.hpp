// Initial guesses for the MPC's SQP.
//
// SQP only finds a local optimum near its starting point, and a unicycle that
// faces an obstacle sitting on the straight line to its goal has a symmetric
// local optimum: stand still (the point-stabilisation deadlock). So each slot
// several candidate input sequences are rolled out through the exact dynamics
// and scored by the MPC cost plus a steep penalty on obstacle penetration; the
// best one seeds SQP:
//   - the previous optimal plan, shifted by one slot (the usual warm start);
//   - the reference feed-forward inputs;
//   - motion primitives: a turn at a few yaw rates and speeds for the first
//     half of the horizon, then straight on. These break the symmetry, since
//     a feasible detour to either side scores better than standing still.
// All of this is deterministic and costs a few dozen rollouts per slot.
#pragma once

#include <vector>

#include "controller/mpc/mpc_problem.hpp"

namespace ugv {

struct WarmStartOptions {
  /// Try motion primitives besides the shifted plan and the feed-forward.
  bool motion_primitives = true;
  /// Penalty per squared metre of obstacle penetration when scoring.
  double penetration_penalty = 1e5;
  /// Another candidate replaces the shifted plan only if it scores this
  /// fraction better: near a symmetric obstacle, ways round either side
  /// score alike, and switching sides every slot leaves the robot dithering.
  double shifted_plan_preference = 0.2;
};

/// The candidate input sequences (K inputs each), in a fixed order, within
/// data.limits.
/// `shifted_plan` may be empty (first slot, or after a reset).
std::vector<std::vector<Input>> warmStartCandidates(const MpcProblemData& data,
                                                    const std::vector<Input>& shifted_plan,
                                                    const WarmStartOptions& options);

/// Cost of the rolled-out candidate plus the penetration penalty.
double scoreRollout(const MpcProblem& problem, const std::vector<double>& z,
                    const WarmStartOptions& options);

struct WarmStart {
  std::vector<double> z;          ///< rollout of the best-scoring candidate
  bool is_shifted_plan = false;   ///< it is the shifted previous plan
  bool scored = false;            ///< some candidate had a finite score
};

/// The best-scoring candidate (first one wins ties; the shifted plan, when
/// given, is favoured by shifted_plan_preference). If no score is finite (a
/// non-finite state), the first candidate, unscored.
WarmStart bestWarmStart(const MpcProblem& problem, const std::vector<Input>& shifted_plan,
                        const WarmStartOptions& options);

}  // namespace ugv
