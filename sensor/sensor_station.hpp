// The plant end of the loop as both ugv_sim and the ugv_sensor process run it:
// the true vehicle, the beacon and the obstacles. Each slot it senses (a
// reading of s_k and the obstacles at k), then steps with the applied input.
//
// Owns its plant, sensor and obstacle field, each with its own random stream;
// copyable (a copy continues independently).
#pragma once

#include <cstdint>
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
  /// Applies `applied` for the current slot; returns the disturbed input.
  Input step(const Input& applied) { return plant_.step(applied); }

  /// The record of the current slot: the true pose and `reference` at its start.
  SensorRecord record(const ReferenceTrajectory& reference) const;

  const Plant& plant() const { return plant_; }
  const ObstacleField& obstacles() const { return obstacles_; }

 private:
  Plant plant_;
  BeaconSensor sensor_;
  ObstacleField obstacles_;
};

}  // namespace ugv
