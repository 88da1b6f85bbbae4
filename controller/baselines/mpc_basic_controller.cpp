#include "controller/baselines/mpc_basic_controller.hpp"

#include <utility>

#include "controller/mpc/mpc_decision.hpp"

namespace ugv {

namespace {

RawLocalizerOptions localizerOptions(const Pose& initial_pose, double ts_s) {
  RawLocalizerOptions o;
  o.ts_s = ts_s;
  o.initial_pose = initial_pose;
  o.stale = StaleHandling::kAsCurrent;
  return o;
}

}  // namespace

MpcBasicController::MpcBasicController(const Pose& initial_pose, const MpcOptions& mpc,
                                       const ReferenceTrajectory& reference)
    : localizer_(localizerOptions(initial_pose, mpc.problem.ts_s)), planner_(mpc, reference) {}

ControlDecision MpcBasicController::step(Slot k, const SensorReading* fresh) {
  if (fresh) {
    localizer_.fuse(fresh->measurement, fresh->generation_slot, k);
    obstacles_ = fresh->obstacles;
  }
  const Pose estimate = localizer_.pose();
  MpcPlan plan = planner_.plan(k, estimate, obstacles_, planner_.deadlineWithin(slot_deadline_));
  ControlDecision decision = decisionFromPlan(k, estimate, std::move(plan));
  // The planner never returns an empty plan (a failed first solve stops).
  localizer_.commit(k, decision.sequence.inputs.front());
  return decision;
}

}  // namespace ugv
