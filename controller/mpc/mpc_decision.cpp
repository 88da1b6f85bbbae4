#include "controller/mpc/mpc_decision.hpp"

#include <utility>

namespace ugv {

ControlDecision decisionFromPlan(Slot k, const Pose& estimate, MpcPlan plan) {
  ControlDecision decision;
  decision.estimate = estimate;
  decision.sequence = ControlSequence{k, std::move(plan.slot_inputs)};
  decision.predicted_path = std::move(plan.node_states);
  decision.status_code = static_cast<int>(plan.status);
  decision.status = toString(plan.status);
  decision.iterations = plan.evaluations;
  decision.route = plan.route;
  decision.guide = plan.guide_events;
  decision.guide_ms = plan.guide_work_ms;
  decision.guide_wait_ms = plan.guide_wait_ms;
  decision.path_window = std::move(plan.path_window);
  decision.time_capped = plan.solver_status == SlsqpStatus::kTimeCap;
  decision.fallback = plan.status == MpcStatus::kFallbackShifted || plan.status == MpcStatus::kFallbackStop ||
                      plan.status == MpcStatus::kFallbackWarmStart;
  return decision;
}

}  // namespace ugv
