#include "sensor/sensor_station.hpp"

namespace ugv {

SensorStation::SensorStation(const PlantOptions& plant, const BeaconSensorOptions& sensor,
                             std::vector<Obstacle> obstacles, std::uint64_t run_seed)
    : plant_(plant, run_seed), sensor_(sensor, run_seed), obstacles_(std::move(obstacles), plant.ts_s) {}

SensorReading SensorStation::sense() {
  const Slot k = plant_.slot();
  return SensorReading{k, sensor_.measure(plant_.pose()), obstacles_.at(k)};
}

SensorRecord SensorStation::record(const ReferenceTrajectory& reference) const {
  SensorRecord r;
  r.slot = plant_.slot();
  r.time_s = static_cast<double>(r.slot) * plant_.options().ts_s;
  r.truth = plant_.pose();
  r.reference = reference.poseAt(r.time_s);
  return r;
}

Input SensorStation::step(const std::optional<Input>& applied, SensorRecord& record) {
  record.applied = applied.value_or(Input{});
  record.input_missing = !applied.has_value();
  return plant_.step(record.applied);
}

}  // namespace ugv
