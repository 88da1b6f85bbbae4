#include "sim/core/simulation.hpp"

#include <utility>

#include "scenario/controller_factory.hpp"

namespace ugv {

Simulation::Simulation(const ScenarioConfig& config)
    : config_(config),
      reference_(config.reference),
      sensor_(config.plant, config.sensor, config.obstacles, config.seed,
              config.robot.commandHoldSlots(config.ts_s)),
      sensor_to_controller_(config.sensor_to_controller, config.seed, "s2c"),
      controller_(makeController(config)),
      controller_to_actuator_(config.controller_to_actuator, config.seed, "c2a"),
      actuator_(config.actuator) {}

TrajectoryRow Simulation::step() {
  const Slot k = slot();
  TrajectoryRow row;
  row.sensor = sensor_.record(reference_);

  row.s2c = linkRecord(k, sensor_to_controller_.send(sensor_.sense(), k));
  std::vector<SensorReading> readings = sensor_to_controller_.deliver(k);
  row.s2c.delivered = static_cast<int>(readings.size());
  StationDecision station = controller_.onSlot(k, std::move(readings));
  row.controller = controllerRecord(k, station, row.s2c.delivered);

  row.c2a = linkRecord(k, controller_to_actuator_.send(station.decision.sequence, k));
  std::vector<ControlSequence> sequences = controller_to_actuator_.deliver(k);
  row.c2a.delivered = static_cast<int>(sequences.size());
  for (ControlSequence& sequence : sequences) actuator_.offer(std::move(sequence), k);
  const ActuationResult actuation = actuator_.actuate(k);
  row.actuator = actuatorRecord(k, actuation, row.c2a.delivered);

  last_decision_ = std::move(station.decision);
  sensor_.step(actuation.input, row.sensor);
  return row;
}

std::vector<TrajectoryRow> runToEnd(Simulation& simulation,
                                    const std::function<bool(const TrajectoryRow&)>& on_row) {
  std::vector<TrajectoryRow> rows;
  rows.reserve(static_cast<std::size_t>(simulation.config().totalSlots() - simulation.slot()));
  while (!simulation.done()) {
    rows.push_back(simulation.step());
    if (on_row && !on_row(rows.back())) break;
  }
  return rows;
}

}  // namespace ugv
