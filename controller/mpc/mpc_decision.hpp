// What both MPC controllers (the paper's and the uncompensated baseline) report
// for a plan, so that their trajectory columns and fallback counts mean the
// same thing; they differ only in where the estimate comes from.
#pragma once

#include "controller/controller.hpp"
#include "controller/mpc/mpc_planner.hpp"

namespace ugv {

/// The decision for `plan`, solved at slot k from `estimate`: the plan's slot
/// inputs as U*_k, its node states as the predicted path, its MpcStatus as the
/// status, and fallback set for the two fallback statuses.
ControlDecision decisionFromPlan(Slot k, const Pose& estimate, MpcPlan plan);

}  // namespace ugv
