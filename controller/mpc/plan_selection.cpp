#include "controller/mpc/plan_selection.hpp"

#include <numeric>

namespace ugv {

const char* toString(MpcStatus status) {
  switch (status) {
    case MpcStatus::kOptimal: return "optimal";
    case MpcStatus::kAcceptedAtCap: return "accepted_at_cap";
    case MpcStatus::kFallbackShifted: return "fallback_shifted";
    case MpcStatus::kFallbackStop: return "fallback_stop";
    case MpcStatus::kFallbackWarmStart: return "fallback_warm_start";
  }
  return "?";
}

std::vector<Input> slotInputs(const MpcProblem& problem, const std::vector<double>& z) {
  std::vector<Input> slots;
  const std::vector<int>& grid = problem.data().interval_slots;
  for (int i = 0; i < problem.data().intervals(); ++i) {
    slots.insert(slots.end(), grid[i], Input{z[MpcProblem::inputOffset(i)], z[MpcProblem::inputOffset(i) + 1]});
  }
  return slots;
}

SelectedPlan selectPlan(const MpcProblem& problem, const SlsqpResult& solved, const std::vector<Input>& previous,
                        const FallbackOptions& options) {
  SelectedPlan plan;
  if (solved.accepted) {
    plan.status = solved.status == SlsqpStatus::kConverged ? MpcStatus::kOptimal : MpcStatus::kAcceptedAtCap;
    plan.cost = solved.cost;
    plan.slot_inputs = slotInputs(problem, solved.z);
    return plan;
  }
  const std::vector<int>& grid = problem.data().interval_slots;
  const BestCandidate pool = bestCandidate(problem, rolledOut(problem, shiftedIntervalInputs(previous, grid)),
                                           options.motion_primitives, options.scoring);
  if (pool.scored && !pool.is_shifted_plan) {
    plan.status = MpcStatus::kFallbackWarmStart;
    plan.slot_inputs = slotInputs(problem, pool.z);
  } else {
    plan.status = previous.empty() ? MpcStatus::kFallbackStop : MpcStatus::kFallbackShifted;
    plan.slot_inputs = shiftedSlotInputs(previous, std::accumulate(grid.begin(), grid.end(), 0));
  }
  return plan;
}

}  // namespace ugv
