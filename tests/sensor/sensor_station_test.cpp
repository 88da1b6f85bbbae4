// SensorStation::step records what the plant applied: the input it was given,
// or, flagged as missing when none reached it, the last input it applied for
// up to command_hold_slots slots in a row (the base's command timeout), then a
// stop (v = omega = 0).
#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "tests/sensor/noiseless_plant.hpp"

#include "sensor/sensor_station.hpp"

namespace ugv {
namespace {

TEST(SensorStation, RecordsTheInputThePlantApplied) {
  SensorStation station(noiselessPlantOptions(), {}, {}, 1, 10);
  const ReferenceTrajectory reference(ReferenceOptions{});
  SensorRecord record = station.record(reference);
  station.step(Input{0.5, 0.1}, record);
  EXPECT_EQ(record.applied.v, 0.5);
  EXPECT_EQ(record.applied.omega, 0.1);
  EXPECT_FALSE(record.input_missing);
  EXPECT_DOUBLE_EQ(station.plant().pose().x, 0.5 * 0.01);  // one Euler step at theta 0
}

TEST(SensorStation, WithoutAnInputAndNoTimeoutThePlantStopsAndSaysSo) {
  SensorStation station(noiselessPlantOptions(), {}, {}, 1, 0);
  const ReferenceTrajectory reference(ReferenceOptions{});
  SensorRecord first = station.record(reference);
  station.step(Input{0.5, 0.1}, first);
  SensorRecord record = station.record(reference);
  const Pose before = station.plant().pose();
  station.step(std::nullopt, record);
  EXPECT_EQ(record.applied.v, 0.0);
  EXPECT_EQ(record.applied.omega, 0.0);
  EXPECT_TRUE(record.input_missing);
  EXPECT_EQ(station.plant().pose().x, before.x);
  EXPECT_EQ(station.plant().pose().y, before.y);
}

TEST(SensorStation, AMissingInputHoldsTheLastOneUntilTheTimeoutThenStops) {
  // Timeout 3 slots: slots 1-3 without an input drive on with slot 0's,
  // slot 4 stops; an input at slot 5 counts the misses from zero again, so
  // slot 6 holds slot 5's.
  SensorStation station(noiselessPlantOptions(), {}, {}, 1, 3);
  const ReferenceTrajectory reference(ReferenceOptions{});
  const Input given{0.5, 0.1}, next{0.25, -0.2};
  std::vector<SensorRecord> records;
  const std::vector<std::optional<Input>> inputs = {given, std::nullopt, std::nullopt, std::nullopt, std::nullopt,
                                                    next, std::nullopt};
  for (const std::optional<Input>& u : inputs) {
    records.push_back(station.record(reference));
    station.step(u, records.back());
  }
  const std::vector<Input> applied = {given, given, given, given, Input{}, next, next};
  for (size_t k = 0; k < inputs.size(); ++k) {
    EXPECT_EQ(records[k].applied.v, applied[k].v) << "slot " << k;
    EXPECT_EQ(records[k].applied.omega, applied[k].omega) << "slot " << k;
    EXPECT_EQ(records[k].input_missing, !inputs[k].has_value()) << "slot " << k;
  }
}

}  // namespace
}  // namespace ugv
