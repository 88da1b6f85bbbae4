// The interface every control algorithm implements (the paper's MPC now; PID,
// LQR and an MPC without compensation as baselines). A controller sees, once
// per slot, the sensor reading the smart receiver has just accepted (if any)
// and returns the whole input sequence it wants applied from this slot on.
//
// Implementations own their state (estimator, previous plan); they are used
// from one thread and need not be copyable.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "common/types.hpp"
#include "controller/deadline.hpp"

namespace ugv {

struct ControlDecision {
  ControlSequence sequence;          ///< U*_k, first element for slot k
  Pose estimate;                     ///< the state estimate the decision used
  std::vector<Pose> predicted_path;  ///< predicted states, if the method has any
  int status_code = 0;               ///< method-specific; 0 = nominal
  std::string status;                ///< readable form of status_code
  int iterations = 0;                ///< solver work (evaluations), 0 if none
  bool fallback = false;             ///< the method could not compute and fell back
  /// The wall-clock cap (real time only) cut the solve short: the decision
  /// may differ from the one lock-step makes from the same inputs.
  bool time_capped = false;
  /// Route guidance (MPC only): 0 none, 1 following a route planned
  /// earlier, 2 route planned at this slot.
  int route = 0;
  /// Path guidance (MPC only): the GuideEvent bits of this slot
  /// (controller/mpc/guidance/path_guide.hpp), 0 when it did nothing.
  int guide = 0;
  /// Wall time (ms) the planner thread spent on the plan this slot took; 0 if none.
  double guide_ms = 0.0;
  /// Of this slot's compute time, how long it waited for that plan (ms):
  /// lock-step adopts a plan at its due slot and waits for it there; real
  /// time never waits.
  double guide_wait_ms = 0.0;
  // What a viewer shows of the decision (the telemetry topics, run.mcap);
  // no decision reads them.
  /// The estimate's covariance over (x, y, theta), row-major (MPC only).
  std::optional<std::array<double, 9>> covariance;
  /// The obstacles the plan kept clear of: predicted to slot k, each radius
  /// grown by the uncertainty margin (MPC only).
  std::vector<Obstacle> kept_clear;
  /// The path guide's path over the horizon, where a window is in force.
  std::vector<Pose> path_window;
};

class Controller {
 public:
  virtual ~Controller() = default;

  /// Decides at slot k. `fresh` is the reading accepted at k by the smart
  /// receiver (fresher than every earlier one), or nullptr if none arrived.
  /// Slots are consecutive, starting at 0.
  virtual ControlDecision step(Slot k, const SensorReading* fresh) = 0;

  /// Called at slot k just before step(k, ...) with the readings delivered
  /// at k that the smart receiver passed over (older than the freshest it
  /// holds, seen for the first time), oldest first. They carry information
  /// the freshest does not (independent noise); a method that can fuse late
  /// information overrides this (the MPC's estimator, see
  /// StateEstimatorOptions::fuse_older_readings). The default ignores them,
  /// as the paper's receiver does.
  virtual void observeOlder(Slot /*k*/, const std::vector<SensorReading>& /*older*/) {}

  /// Called before each step() (ControllerStation::onSlot) with the
  /// wall-clock time by which that step must have decided: in real time the
  /// slot's point for its packet, in lock-step none (no clock decides
  /// there). A method whose work can be cut short (the MPC) stops there and
  /// says so (ControlDecision::time_capped); the default ignores it, as
  /// methods of fixed, tiny cost may.
  virtual void setSlotDeadline(const Deadline& /*deadline*/) {}
};

}  // namespace ugv
