#include "sim/core/simulation.hpp"

#include <utility>

#include "scenario/controller_factory.hpp"

namespace ugv {

Simulation::Simulation(const ScenarioConfig& config)
    : config_(config),
      reference_(config.reference),
      sensor_(config.plant, config.sensor, config.obstacles, config.seed),
      sensor_to_controller_(config.sensor_to_controller, config.seed, "s2c"),
      controller_(makeController(config)),
      controller_to_actuator_(config.controller_to_actuator, config.seed, "c2a"),
      actuator_(config.actuator) {}

TrajectoryRow Simulation::step() {
  const Slot k = slot();
  TrajectoryRow row;
  row.slot = k;
  row.time_s = static_cast<double>(k) * config_.ts_s;
  row.truth = sensor_.plant().pose();
  row.reference = reference_.poseAt(row.time_s);

  const PacketFate sensor_fate = sensor_to_controller_.send(sensor_.sense(), k);
  row.s2c_dropped = sensor_fate.dropped;
  row.s2c_delay = sensor_fate.delay_slots;

  StationDecision station = controller_.onSlot(k, sensor_to_controller_.deliver(k));
  last_compute_ms_ = station.compute_ms;
  if (station.accepted) row.measurement = *station.accepted;
  row.sensor_age = station.sensor_age;
  row.estimate = station.decision.estimate;
  row.controller_status = station.decision.status_code;
  row.controller_status_name = station.decision.status;
  row.controller_iterations = station.decision.iterations;
  row.controller_fallback = station.decision.fallback;
  row.controller_route = station.decision.route;

  const PacketFate control_fate = controller_to_actuator_.send(station.decision.sequence, k);
  row.c2a_dropped = control_fate.dropped;
  row.c2a_delay = control_fate.delay_slots;
  for (ControlSequence& sequence : controller_to_actuator_.deliver(k)) {
    actuator_.offer(std::move(sequence), k);
  }
  const ActuationResult actuation = actuator_.actuate(k);
  row.applied = actuation.input;
  row.control_age = actuation.sequence_age;
  row.buffer_exhausted = actuation.buffer_exhausted;

  last_predicted_path_ = std::move(station.decision.predicted_path);
  sensor_.step(actuation.input);
  return row;
}

}  // namespace ugv
