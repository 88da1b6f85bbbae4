// The plant end of the loop as both ugv_sim and the ugv_sensor process run it:
// the true vehicle, the beacon and the obstacles. Each slot it senses (a
// reading of s_k and the obstacles at k), then steps with the applied input.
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
  SensorStation(const PlantOptions& plant, const BeaconSensorOptions& sensor,
                std::vector<Obstacle> obstacles, std::uint64_t run_seed);

  /// The reading for the current slot (plant().slot()).
  SensorReading sense();
  /// The record of the current slot: the true pose and `reference` at its
  /// start; step() fills in what was applied.
  SensorRecord record(const ReferenceTrajectory& reference) const;
  /// Applies `applied` for the current slot, or stops (v = omega = 0) if
  /// there is none, and says so in `record` (this slot's); returns the
  /// disturbed input.
  Input step(const std::optional<Input>& applied, SensorRecord& record);

  const Plant& plant() const { return plant_; }
  const ObstacleField& obstacles() const { return obstacles_; }

 private:
  Plant plant_;
  BeaconSensor sensor_;
  ObstacleField obstacles_;
};

}  // namespace ugv
