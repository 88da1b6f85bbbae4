// SensorStation::step records what the plant applied: the input it was given,
// or a stop (v = omega = 0) flagged as missing when none reached it.
#include <gtest/gtest.h>

#include "tests/sensor/noiseless_plant.hpp"

#include "sensor/sensor_station.hpp"

namespace ugv {
namespace {

TEST(SensorStation, RecordsTheInputThePlantApplied) {
  SensorStation station(noiselessPlantOptions(), {}, {}, 1);
  const ReferenceTrajectory reference(ReferenceOptions{});
  SensorRecord record = station.record(reference);
  station.step(Input{0.5, 0.1}, record);
  EXPECT_EQ(record.applied.v, 0.5);
  EXPECT_EQ(record.applied.omega, 0.1);
  EXPECT_FALSE(record.input_missing);
  EXPECT_DOUBLE_EQ(station.plant().pose().x, 0.5 * 0.01);  // one Euler step at theta 0
}

TEST(SensorStation, WithoutAnInputThePlantStopsAndSaysSo) {
  SensorStation station(noiselessPlantOptions(), {}, {}, 1);
  const ReferenceTrajectory reference(ReferenceOptions{});
  SensorRecord record = station.record(reference);
  const Pose before = station.plant().pose();
  station.step(std::nullopt, record);
  EXPECT_EQ(record.applied.v, 0.0);
  EXPECT_EQ(record.applied.omega, 0.0);
  EXPECT_TRUE(record.input_missing);
  EXPECT_EQ(station.plant().pose().x, before.x);
  EXPECT_EQ(station.plant().pose().y, before.y);
}

}  // namespace
}  // namespace ugv
