// The plant end of the loop as both ugv_sim and the ugv_sensor process run it:
// the true vehicle, the beacon and the obstacles. Each slot it senses (a
// reading of s_k and the obstacles at k), then steps with the applied input.
// A slot without one (real time: the actuator's input came after the step;
// or the input was refused) is driven as a vehicle's base drives it: with
// the last input it applied, for up to command_hold_slots slots in a row
// (its command timeout, robot.command_timeout_ms), then with a stop.
//
// Owns its plant, sensor and obstacle field, each with its own random stream;
// copyable (a copy continues independently).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "common/reference.hpp"
#include "common/slot_record.hpp"
#include "sensor/beacon_sensor.hpp"
#include "sensor/obstacle_field.hpp"
#include "sensor/plant.hpp"

namespace ugv {

class SensorStation {
 public:
  /// `command_hold_slots`: slots in a row a missing input is replaced by the
  /// last one applied (0: a stop at once).
  SensorStation(const PlantOptions& plant, const BeaconSensorOptions& sensor, std::vector<Obstacle> obstacles,
                std::uint64_t run_seed, int command_hold_slots);

  /// The reading for the current slot (plant().slot()).
  SensorReading sense();
  /// The record of the current slot: the true pose and `reference` at its
  /// start; step() fills in what was applied.
  SensorRecord record(const ReferenceTrajectory& reference) const;
  /// Applies `applied` for the current slot; without one, the last input
  /// applied, for at most command_hold_slots slots in a row without their
  /// input, then a stop (v = omega = 0). `record` (this slot's) says what was
  /// applied and whether the slot's own input was missing; returns the
  /// disturbed input.
  Input step(const std::optional<Input>& applied, SensorRecord& record);

  const Plant& plant() const { return plant_; }
  const ObstacleField& obstacles() const { return obstacles_; }

 private:
  Plant plant_;
  BeaconSensor sensor_;
  ObstacleField obstacles_;
  int command_hold_slots_;
  Input last_applied_{};
  int missed_in_a_row_ = 0;
};

}  // namespace ugv
