// Scenario files: the bundled ones carry the paper's parameters, and every
// kind of bad input is a ConfigError that names the file, the key and what
// was expected.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "common/angles.hpp"
#include "scenario/config_error.hpp"
#include "scenario/scenario_config.hpp"

namespace ugv {
namespace {

std::string scenario(const std::string& name) {
  return std::string(UGV_SOURCE_DIR) + "/deploy/scenarios/" + name + ".yaml";
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = std::string(UGV_BINARY_DIR) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ScenarioFiles, CircleHasThePapersNominalParameters) {
  const ScenarioConfig c = loadScenario(scenario("circle"));
  EXPECT_DOUBLE_EQ(c.ts_s, 0.01);
  EXPECT_EQ(c.totalSlots(), 5000);
  EXPECT_EQ(c.controller.mpc.problem.horizon_slots, 100);
  EXPECT_DOUBLE_EQ(c.plant.input_speed_noise_std, 0.005);
  EXPECT_DOUBLE_EQ(c.plant.input_yaw_rate_noise_std, 0.0349);
  EXPECT_DOUBLE_EQ(c.sensor.range_noise_std, 0.1);
  EXPECT_DOUBLE_EQ(c.sensor.bearing_noise_std, 0.0349);
  EXPECT_DOUBLE_EQ(c.sensor_to_controller.snr_db, 15.0);
  EXPECT_EQ(c.sensor_to_controller.max_delay_slots, 5);
  EXPECT_DOUBLE_EQ(c.controller_to_actuator.snr_db, 20.0);
  EXPECT_EQ(c.controller_to_actuator.max_delay_slots, 1);
  EXPECT_EQ(c.sensor_to_controller.block_length, 100);
  EXPECT_DOUBLE_EQ(c.sensor_to_controller.code_rate, 1.0);
  EXPECT_DOUBLE_EQ(c.robot.radius_m, 0.34);
  EXPECT_DOUBLE_EQ(c.robot.safety_radius_m, 0.54);
  EXPECT_DOUBLE_EQ(c.robot.limits.max_speed, 1.0);
  EXPECT_NEAR(c.robot.limits.max_yaw_rate, degToRad(140.0), 1e-12);
  EXPECT_EQ(c.robot.commandHoldSlots(c.ts_s), 10);  // 100 ms
  EXPECT_DOUBLE_EQ(c.plant.initial_pose.x, 5.0);
  EXPECT_NEAR(c.plant.initial_pose.theta, kPi / 2, 1e-12);
  ASSERT_EQ(c.obstacles.size(), 8u);
  EXPECT_DOUBLE_EQ(c.obstacles[1].y, 4.5);
  EXPECT_DOUBLE_EQ(c.obstacles[1].radius, 0.5);
  EXPECT_DOUBLE_EQ(c.obstacles[7].speed, 0.5);
  EXPECT_NEAR(c.obstacles[7].heading, -kPi, 1e-12);
  // The EKF is told the true noise levels and starts at the initial pose.
  EXPECT_DOUBLE_EQ(c.controller.estimator.ekf.range_std, 0.1);
  EXPECT_DOUBLE_EQ(c.controller.estimator.ekf.initial_pose.y, 0.0);
}

TEST(ScenarioFiles, EightAndPointStartWhereThePaperSays) {
  const ScenarioConfig eight = loadScenario(scenario("eight"));
  EXPECT_EQ(eight.reference.kind, ReferenceKind::kEight);
  EXPECT_NEAR(eight.plant.initial_pose.theta, kPi / 4, 1e-12);  // on the reference at slot 0
  const ScenarioConfig point = loadScenario(scenario("point_stabilization"));
  EXPECT_EQ(point.totalSlots(), 2000);
  EXPECT_DOUBLE_EQ(point.reference.goal.x, 1.5);
  ASSERT_EQ(point.obstacles.size(), 1u);
  EXPECT_DOUBLE_EQ(point.obstacles[0].radius, 0.15);
}

TEST(ScenarioOverrides, SetAndSeedReplaceFileValues) {
  const ScenarioConfig c = loadScenario(scenario("circle"),
                                        {"channel.sensor_to_controller.snr_db=5", "controller.mpc.horizon_slots=20",
                                         "controller.mpc.interval_slots=5", "controller.compensation=replay"},
                                        42);
  EXPECT_DOUBLE_EQ(c.sensor_to_controller.snr_db, 5.0);
  EXPECT_EQ(c.controller.mpc.problem.interval_slots, (std::vector<int>{5, 5, 5, 5}));
  EXPECT_EQ(c.controller.estimator.compensation, CompensationMode::kReplay);
  EXPECT_EQ(c.seed, 42u);
}

// Expects a ConfigError whose message names `key` and contains `expectation`.
void expectError(const std::string& file, const std::vector<std::string>& overrides, const std::string& key,
                 const std::string& expectation) {
  try {
    loadScenario(file, overrides);
    FAIL() << "accepted a bad config; expected an error on " << key;
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(file), std::string::npos) << message;
    EXPECT_NE(message.find(key), std::string::npos) << message;
    EXPECT_NE(message.find(expectation), std::string::npos) << message;
  }
}

TEST(ScenarioErrors, EachBadInputNamesFileKeyAndExpectation) {
  const std::string circle = scenario("circle");
  expectError(circle, {"channel.sensor_to_controller.snr_dbb=3"}, "channel.sensor_to_controller.snr_dbb",
              "unknown key");
  expectError(circle, {"duration_s=abc"}, "duration_s", "expected a finite number");
  expectError(circle, {"duration_s=-1"}, "duration_s", "> 0");
  expectError(circle, {"channel.sensor_to_controller.max_delay_ms=15"},
              "channel.sensor_to_controller.max_delay_ms", "whole number of slots");
  expectError(circle, {"channel.controller_to_actuator.loss_model=gilbert"},
              "channel.controller_to_actuator.loss_model", "one of {paper, outage, gilbert_elliott, trace}");
  expectError(circle, {"controller.mpc.horizon_slots=1.5"}, "controller.mpc.horizon_slots", "integer");
  expectError(circle, {"controller.mpc.interval_slots=[5,5]"}, "controller.mpc.interval_slots",
              "summing to horizon_slots");
  expectError(circle, {"controller.mpc.interval_slots=50"}, "controller.mpc.interval_slots", "safety_radius_m");
  expectError(circle, {"controller.mpc.state_weights=[1,2]"}, "controller.mpc.state_weights", "list of 3");
  expectError(circle, {"obstacles.static=[{x: 1, y: 2}]"}, "obstacles.static[0].radius_m", "required");
  expectError(circle, {"robot.safety_radius_m=0.2"}, "robot.safety_radius_m", ">= robot.radius_m");
  expectError(circle, {"robot.command_timeout_ms=-5"}, "robot.command_timeout_ms", "a number in [0, 10000]");
  expectError(circle, {"controller.mpc.park_align_off_m=0.02"}, "controller.mpc.park_align_off_m",
              "less than park_align_on_m");
  expectError(circle, {"run.mode=fast"}, "run.mode", "one of {lockstep, realtime}");
  expectError(circle, {"controller.ekf=3"}, "controller.ekf", "expected a mapping");
  expectError(circle, {"seed=-3"}, "seed", "integer in [0");
  expectError(circle, {"controller.mpc.route.grid_m=0.01"}, "controller.mpc.route.step_s", "between 1 and 7 cells");
  expectError(circle, {"controller.mpc.route.look_ahead=6"}, "controller.mpc.route.look_ahead", "unknown key");
  expectError(circle, {"controller.mpc.route.look_ahead_s=60"}, "controller.mpc.route.look_ahead_s",
              "at most 100 steps");
  expectError(circle, {"controller.mpc.route.look_ahead_s=20", "controller.mpc.route.grid_m=0.05",
                       "controller.mpc.route.step_s=0.3"},
              "controller.mpc.route.grid_m", "at most 801 cells");
}

TEST(ScenarioErrors, MissingAndMalformedFiles) {
  expectError("/nonexistent/scenario.yaml", {}, "", "cannot open");
  const std::string broken = writeTemp("broken.yaml", "seed: [1, 2\nduration_s: 3\n");
  expectError(broken, {}, "", "not valid YAML");
  const std::string list = writeTemp("list.yaml", "- 1\n- 2\n");
  expectError(list, {}, "", "mapping");
}

TEST(ScenarioErrors, MalformedOverride) {
  const std::string circle = scenario("circle");
  expectError(circle, {"noequals"}, "", "key.path=value");
  expectError(circle, {"seed.inner=3"}, "seed.inner", "not a mapping");
}

}  // namespace
}  // namespace ugv
