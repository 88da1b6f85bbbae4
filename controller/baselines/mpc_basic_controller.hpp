// The MPC baseline of [mao2020robust] as the paper compares against it: the
// same planner as MpcController (so the same cost, constraints and obstacle
// avoidance), but no measurement filtering and no loss or delay compensation.
//
// The estimate handed to the planner is RawLocalizer in kAsCurrent mode: the
// freshest reading inverted to a position, the heading dead-reckoned with the
// first input of each plan sent. A stale reading is used as if it described
// the current slot, vehicle and obstacles alike: the obstacles of the freshest
// reading are given to the planner as their state now, with no extrapolation
// over the reading's age (the planner still predicts them over its horizon).
// Everything MpcController adds on top of the planner is thus switched off,
// and nothing else differs.
//
// Owns its localizer and planner; copyable, but held by pointer as a Controller.
#pragma once

#include <vector>

#include "controller/controller.hpp"
#include "controller/mpc/mpc_planner.hpp"
#include "controller/estimation/raw_localizer.hpp"

namespace ugv {

class MpcBasicController final : public Controller {
 public:
  /// `initial_pose`: the prior position (until the first reading) and the
  /// heading dead reckoning starts from.
  MpcBasicController(const Pose& initial_pose, const MpcOptions& mpc, const ReferenceTrajectory& reference);

  ControlDecision step(Slot k, const SensorReading* fresh) override;
  /// The next step's plan ends by `deadline` (MpcPlanner::deadlineWithin).
  void setSlotDeadline(const Deadline& deadline) override { slot_deadline_ = deadline; }

  const RawLocalizer& localizer() const { return localizer_; }
  const MpcPlanner& planner() const { return planner_; }

 private:
  RawLocalizer localizer_;
  MpcPlanner planner_;
  std::vector<Obstacle> obstacles_;  // of the freshest reading, taken as current
  Deadline slot_deadline_;  ///< none until real time sets one
};

}  // namespace ugv
