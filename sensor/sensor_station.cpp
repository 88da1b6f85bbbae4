#include "sensor/sensor_station.hpp"

namespace ugv {

SensorStation::SensorStation(const PlantOptions& plant, const BeaconSensorOptions& sensor,
                             std::vector<Obstacle> obstacles, std::uint64_t run_seed, int command_hold_slots)
    : plant_(plant, run_seed),
      sensor_(sensor, run_seed),
      obstacles_(std::move(obstacles), plant.ts_s),
      command_hold_slots_(command_hold_slots) {}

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
  missed_in_a_row_ = applied ? 0 : missed_in_a_row_ + 1;
  record.input_missing = !applied.has_value();
  record.applied = applied ? *applied : missed_in_a_row_ <= command_hold_slots_ ? last_applied_ : Input{};
  last_applied_ = record.applied;
  return plant_.step(record.applied);
}

}  // namespace ugv
