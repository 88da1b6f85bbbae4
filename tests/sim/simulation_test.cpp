// The single-process run: determinism, the CSV schema round trip, and the
// metrics against hand-computed figures.
#include <gtest/gtest.h>

#include <cmath>

#include "scenario/scenario_config.hpp"
#include "sim/core/metrics.hpp"
#include "sim/core/simulation.hpp"
#include "sim/core/trajectory_row.hpp"

namespace ugv {
namespace {

ScenarioConfig scenario(const std::string& name, std::vector<std::string> overrides = {}) {
  return loadScenario(std::string(UGV_SOURCE_DIR) + "/deploy/scenarios/" + name + ".yaml", overrides);
}

std::vector<std::string> runLines(const ScenarioConfig& config) {
  Simulation simulation(config);
  std::vector<std::string> lines;
  while (!simulation.done()) lines.push_back(toCsvLine(simulation.step()));
  return lines;
}

class SeededRun : public ::testing::TestWithParam<std::string> {};

TEST_P(SeededRun, SameConfigAndSeedGiveIdenticalRows) {
  const ScenarioConfig config = scenario(GetParam(), {"duration_s=2"});
  const auto first = runLines(config);
  const auto second = runLines(config);
  ASSERT_EQ(first.size(), 200u);
  EXPECT_EQ(first, second);
}

TEST_P(SeededRun, AnotherSeedGivesAnotherRun) {
  ScenarioConfig config = scenario(GetParam(), {"duration_s=1"});
  const auto first = runLines(config);
  config.seed += 1;
  EXPECT_NE(first, runLines(config));
}

INSTANTIATE_TEST_SUITE_P(Scenarios, SeededRun, ::testing::Values("circle", "eight", "point_stabilization"));

TEST(Simulation, FollowsTheLoopOrderOfAlgorithmOne) {
  // A perfect channel and no noise: the first measurement reaches the
  // controller in its own slot, and the first plan's first element is
  // applied in slot 0.
  const ScenarioConfig config = scenario(
      "circle", {"duration_s=0.05", "channel.sensor_to_controller.snr_db=300",
                 "channel.sensor_to_controller.max_delay_ms=0", "channel.controller_to_actuator.snr_db=300",
                 "channel.controller_to_actuator.max_delay_ms=0", "noise.range_std_m=0", "noise.bearing_std_rad=0",
                 "noise.input_speed_std_mps=0", "noise.input_yaw_rate_std_radps=0"});
  Simulation simulation(config);
  const TrajectoryRow row = simulation.step();
  ASSERT_TRUE(row.measurement().has_value());
  EXPECT_EQ(row.measurement()->generation_slot, 0);
  EXPECT_DOUBLE_EQ(row.measurement()->measurement.range, 5.0);
  EXPECT_EQ(row.controller.sensor_age, 0);
  EXPECT_EQ(row.actuator.control_age, 0);
  EXPECT_FALSE(row.actuator.buffer_exhausted);
  // The vehicle then moves by exactly one Euler step of the applied input.
  const TrajectoryRow next = simulation.step();
  EXPECT_NEAR(next.sensor.truth.x, 5.0 + 0.01 * row.actuator.applied.v * std::cos(0.5 * 3.14159265358979323846), 1e-15);
  EXPECT_NEAR(next.sensor.truth.y, 0.01 * row.actuator.applied.v, 1e-15);
  EXPECT_NEAR(next.sensor.truth.theta, 0.5 * 3.14159265358979323846 + 0.01 * row.actuator.applied.omega, 1e-15);
}

TEST(TrajectoryCsv, LinesRoundTripExactly) {
  TrajectoryRow row;
  row.sensor.slot = 17;
  row.sensor.time_s = 0.17;
  row.sensor.truth = {0.1 + 0.2, -1.0 / 3.0, 2.5e-17};
  row.sensor.reference = {5.0, 0.0, 1.5707963267948966};
  row.controller.estimate = {4.999999999999, 1e-300, -3.141592653589793};
  row.actuator.applied = {0.6283185307179586, 0.12566370614359174};
  row.controller.meas_slot = 15;
  row.controller.meas_range = 5.000000001;
  row.controller.meas_bearing = -0.0002;
  row.controller.sensor_age = 2;
  row.actuator.control_age = 0;
  row.s2c.dropped = true;
  row.c2a.delay = 1;
  row.controller.status = 1;
  row.controller.status_name = "accepted_at_cap";
  row.controller.iterations = 23;
  row.controller.route = 2;
  row.actuator.buffer_exhausted = true;
  const auto parsed = parseCsvLine(toCsvLine(row));
  ASSERT_TRUE(parsed.has_value());
  EXPECT_EQ(toCsvLine(*parsed), toCsvLine(row));
  EXPECT_EQ(parsed->sensor.truth.x, row.sensor.truth.x);  // bit for bit
  EXPECT_EQ(parsed->controller.estimate.y, row.controller.estimate.y);
  EXPECT_EQ(parsed->measurement()->generation_slot, 15);
  EXPECT_EQ(parsed->controller.slot, 17);  // every record gets the row's slot
  EXPECT_EQ(parsed->controller.route, 2);
  EXPECT_TRUE(parsed->actuator.buffer_exhausted);
  EXPECT_FALSE(parseCsvLine("1,2,3").has_value());
  EXPECT_FALSE(parseCsvLine(std::string(trajectoryCsvHeader())).has_value());
}

TEST(Metrics, HandComputedFigures) {
  ScenarioConfig config = scenario("point_stabilization");  // one static obstacle at (0.5, 0.5), r 0.15
  std::vector<TrajectoryRow> rows(4);
  for (int k = 0; k < 4; ++k) {
    rows[k].sensor.slot = k;
    rows[k].controller.compute_ms = k + 1.0;
    rows[k].sensor.reference = {1.5, 1.5, 0.0};
  }
  rows[0].sensor.truth = {1.5, 1.0, 0.1};  // 0.5 m off, heading +0.1 rad
  rows[1].sensor.truth = {1.5, 1.5, -0.1};
  rows[2].sensor.truth = {0.5, 0.5 + 0.4, 3.1};  // 0.4 from the obstacle centre: clearance 0.4-0.34-0.15 < 0
  rows[3].sensor.truth = {1.5, 1.8, -3.1};       // heading error wraps: |wrap(-3.1)| = 3.1 rad
  rows[3].s2c.dropped = true;
  rows[1].s2c.delay = 3;
  rows[2].s2c.delay = 1;
  rows[3].controller.fallback = true;
  rows[1].controller.route = 2;  // planned at 1, followed at 2
  rows[2].controller.route = 1;
  for (auto& r : rows) r.controller.estimate = r.sensor.truth;
  rows[0].controller.estimate.x += 0.3;  // estimation error only in slot 0
  config.ts_s = 1.0;          // last 2 s = the last 2 rows
  const RunMetrics m = computeMetrics(rows, config);
  const double d2 = std::hypot(1.0, 0.6);
  EXPECT_NEAR(m.mean_position_error_m, (0.5 + 0.0 + d2 + 0.3) / 4, 1e-12);
  EXPECT_NEAR(m.mean_heading_error_deg, (0.1 + 0.1 + 3.1 + 3.1) / 4 * 180 / 3.14159265358979323846, 1e-9);
  EXPECT_NEAR(m.steady_state_position_error_m, (d2 + 0.3) / 2, 1e-12);
  // Errors 0.5, 0, 1.17, 0.3 m: the last row is outside 5 cm, so the run never
  // settles (its duration, 4 s); within 0.35 m it stays from row 3 on (3 s).
  EXPECT_DOUBLE_EQ(m.settling_time_s, 4.0);
  MetricsOptions wide;
  wide.settling_band_m = 0.35;
  EXPECT_DOUBLE_EQ(computeMetrics(rows, config, wide).settling_time_s, 3.0);
  EXPECT_NEAR(m.min_clearance_m, 0.4 - 0.34 - 0.15, 1e-12);
  EXPECT_EQ(m.collisions, 1);
  EXPECT_NEAR(m.position_rmse_m, std::sqrt(0.09 / 4), 1e-12);
  EXPECT_EQ(m.sensor_to_controller.packets, 4);
  EXPECT_EQ(m.sensor_to_controller.dropped, 1);
  EXPECT_DOUBLE_EQ(m.sensor_to_controller.packet_error_rate, 0.25);
  EXPECT_DOUBLE_EQ(m.sensor_to_controller.mean_delay_slots, 4.0 / 3.0);
  EXPECT_EQ(m.solver_fallbacks, 1);
  EXPECT_EQ(m.route_slots, 2);
  EXPECT_EQ(m.route_replans, 1);
  EXPECT_DOUBLE_EQ(m.solve_ms.median, 2.0);
  EXPECT_DOUBLE_EQ(m.solve_ms.max, 4.0);
  EXPECT_DOUBLE_EQ(m.solve_ms.mean, 2.5);
}

TEST(Metrics, NearestRankPercentiles) {
  std::vector<double> values;
  for (int i = 100; i >= 1; --i) values.push_back(i);
  const Percentiles p = percentiles(values);
  EXPECT_DOUBLE_EQ(p.median, 50.0);
  EXPECT_DOUBLE_EQ(p.p95, 95.0);
  EXPECT_DOUBLE_EQ(p.p99, 99.0);
  EXPECT_DOUBLE_EQ(p.max, 100.0);
}

}  // namespace
}  // namespace ugv
