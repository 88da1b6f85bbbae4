// The single-process reference run: the whole loop of Algorithm 1, slot by
// slot, calling the same classes the distributed processes wrap, in the order
// of the lockstep ring:
//   1. the plant senses s_k and the obstacles; the S->C link decides the
//      packet's fate;
//   2. the S->C link delivers what is due at k; the controller station
//      (smart receiver + controller) decides U*_k;
//   3. the C->A link decides U*_k's fate and delivers what is due at k;
//   4. the actuator applies its element for k; the plant steps to k+1.
// Deterministic: a pure function of the ScenarioConfig (seed included).
// Owns every component; not copyable.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "actuator/actuator_logic.hpp"
#include "channel/channel_link.hpp"
#include "scenario/scenario_config.hpp"
#include "controller/controller_station.hpp"
#include "sensor/sensor_station.hpp"
#include "sim/core/trajectory_row.hpp"

namespace ugv {

class Simulation {
 public:
  explicit Simulation(const ScenarioConfig& config);

  /// Runs the current slot and returns its row; then advances.
  TrajectoryRow step();
  /// The controller's predicted states in the last step() (MPC: the shooting
  /// nodes, LQR: its rollout; empty for methods without a prediction).
  const std::vector<Pose>& lastPredictedPath() const { return last_decision_.predicted_path; }
  /// The controller's whole decision in the last step().
  const ControlDecision& lastDecision() const { return last_decision_; }

  Slot slot() const { return sensor_.plant().slot(); }
  bool done() const { return slot() >= config_.totalSlots(); }

  const ScenarioConfig& config() const { return config_; }
  const ActuatorLogic& actuator() const { return actuator_; }
  const ControllerStation& controllerStation() const { return controller_; }

 private:
  ScenarioConfig config_;
  ReferenceTrajectory reference_;
  SensorStation sensor_;
  ChannelLink<SensorReading> sensor_to_controller_;
  ControllerStation controller_;
  ChannelLink<ControlSequence> controller_to_actuator_;
  ActuatorLogic actuator_;
  ControlDecision last_decision_;
};

/// Runs `simulation` from its current slot to the end and returns every
/// row. `on_row`, if given, is called after each slot and may stop the run
/// early by returning false (ugv_sim: outputs, progress, signals).
std::vector<TrajectoryRow> runToEnd(Simulation& simulation,
                                    const std::function<bool(const TrajectoryRow&)>& on_row = {});

}  // namespace ugv
