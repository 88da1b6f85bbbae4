// Plan selection, the MPC's last stage: which input sequence is sent.
//
// An accepted solve (every constraint within the solver's acceptance
// tolerance) is sent as it is. Otherwise the plan comes from the fallback
// pool: the warm-start candidates (warm_start.hpp: shifted previous plan,
// feed-forward and, with FallbackOptions::motion_primitives, the primitives)
// scored on this slot's problem. When the estimate has moved so that the old
// plan drives into an obstacle, a candidate that backs away scores better:
// keeping the old plan then would drive on into it. When the shifted plan
// scores best (or nothing scores), the previous plan shifted by one slot is
// sent at full resolution, and with no previous plan, a stop.
#pragma once

#include <vector>

#include "controller/mpc/mpc_problem.hpp"
#include "controller/mpc/slsqp_solver.hpp"
#include "controller/mpc/warm_start.hpp"

namespace ugv {

struct FallbackOptions {
  /// The pool holds the motion primitives besides the shifted plan and the
  /// feed-forward. Off, a failed solve near an obstacle can only keep its
  /// old plan, which may drive on into it.
  bool motion_primitives = true;
  CandidateScoring scoring;
};

enum class MpcStatus {
  kOptimal,          ///< SLSQP converged to a feasible point
  kAcceptedAtCap,    ///< stopped by a cap or round-off, but feasible: used as is
  kFallbackShifted,  ///< solve failed or infeasible: previous plan shifted by one
  kFallbackStop,     ///< failed with no previous plan and no scored candidate: stop
  /// Failed, and a candidate of the fallback pool scored better than the
  /// shifted previous plan (lower cost plus obstacle penetration): that one.
  kFallbackWarmStart
};

const char* toString(MpcStatus status);

struct SelectedPlan {
  MpcStatus status = MpcStatus::kFallbackStop;
  std::vector<Input> slot_inputs;  ///< N inputs, slot k .. k+N-1
  double cost = 0.0;               ///< the solve's cost when accepted, else 0
  bool fallback() const { return status != MpcStatus::kOptimal && status != MpcStatus::kAcceptedAtCap; }
};

/// Interval inputs of z expanded to the slots of problem's grid.
std::vector<Input> slotInputs(const MpcProblem& problem, const std::vector<double>& z);

/// The plan to send for `solved`, given U*_{k-1} (`previous`, empty before
/// the first plan).
SelectedPlan selectPlan(const MpcProblem& problem, const SlsqpResult& solved, const std::vector<Input>& previous,
                        const FallbackOptions& options);

}  // namespace ugv
