// controller.algorithm and the baselines' sections: parsing, defaults taken
// from the robot and the MPC, validation, and the factory.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/angles.hpp"
#include "channel/link_emulator.hpp"
#include "scenario/config_error.hpp"
#include "scenario/controller_factory.hpp"
#include "scenario/scenario_config.hpp"
#include "controller/baselines/lqr_controller.hpp"
#include "controller/baselines/mpc_basic_controller.hpp"
#include "controller/mpc/mpc_controller.hpp"
#include "controller/baselines/pid_controller.hpp"

namespace ugv {
namespace {

const std::string kCircle = std::string(UGV_SOURCE_DIR) + "/deploy/scenarios/circle.yaml";

ScenarioConfig load(const std::vector<std::string>& overrides) { return loadScenario(kCircle, overrides); }

// The key a rejected override is reported under.
std::string rejectedKey(const std::vector<std::string>& overrides) {
  try {
    load(overrides);
  } catch (const ConfigError& e) {
    return e.key();
  }
  return "(accepted)";
}

TEST(ControllerConfig, AlgorithmSelectsTheController) {
  EXPECT_EQ(load({}).controller.algorithm, ControllerAlgorithm::kMpc);
  const auto controller = [](const std::string& name) {
    return makeController(load({"controller.algorithm=" + name}));
  };
  EXPECT_NE(dynamic_cast<MpcController*>(controller("mpc").get()), nullptr);
  EXPECT_NE(dynamic_cast<MpcBasicController*>(controller("mpc_basic").get()), nullptr);
  EXPECT_NE(dynamic_cast<MpcBasicController*>(controller("mpc_basic_guided").get()), nullptr);
  EXPECT_NE(dynamic_cast<PidController*>(controller("pid").get()), nullptr);
  EXPECT_NE(dynamic_cast<LqrController*>(controller("lqr").get()), nullptr);
  for (ControllerAlgorithm a : {ControllerAlgorithm::kMpc, ControllerAlgorithm::kMpcBasic,
                                ControllerAlgorithm::kMpcBasicGuided, ControllerAlgorithm::kPid,
                                ControllerAlgorithm::kLqr}) {
    EXPECT_EQ(load({std::string("controller.algorithm=") + toString(a)}).controller.algorithm, a);
  }
  EXPECT_EQ(rejectedKey({"controller.algorithm=pd"}), "controller.algorithm");
}

// The cited baseline has none of the project's guidance; the guided variant
// keeps the scenario's.
TEST(ControllerConfig, ExpectedActuationFollowsTheControllerToActuatorLink) {
  // Nominal C->A link: 10 ms = 1 slot of delay, so lags 0..4; U*_k is held
  // in slot k when it came at once (1/2) and was not lost, U*_{k-1} when it
  // was not lost and U*_k did not come.
  const ScenarioConfig nominal = load({});
  const double p = analyticalPacketErrorRate(nominal.controller_to_actuator);
  const std::vector<double>& w = nominal.controller.estimator.actuation_lag_probabilities;
  ASSERT_EQ(w.size(), 5u);
  EXPECT_DOUBLE_EQ(w[0], (1.0 - p) * 0.5);
  EXPECT_DOUBLE_EQ(w[1], (1.0 - p) * (1.0 - (1.0 - p) * 0.5));
  // Delays up to 30 ms: 4 steps of a_i = (1 - p)(i + 1) / 4, and 3 more lags.
  const ScenarioConfig slow = load({"channel.controller_to_actuator.max_delay_ms=30"});
  EXPECT_EQ(slow.controller.estimator.actuation_lag_probabilities.size(), 7u);
  EXPECT_TRUE(load({"controller.expected_actuation=false"}).controller.estimator.actuation_lag_probabilities.empty());
  EXPECT_EQ(rejectedKey({"controller.expected_actuation=maybe"}), "controller.expected_actuation");
}

TEST(ControllerConfig, MpcBasicPlansWithoutGuidance) {
  const auto planner = [](const std::string& name) {
    const auto c = makeController(load({"controller.algorithm=" + name}));
    return dynamic_cast<MpcBasicController&>(*c).planner().options();
  };
  const MpcOptions basic = planner("mpc_basic"), guided = planner("mpc_basic_guided");
  EXPECT_FALSE(basic.guidance.route.enabled);
  EXPECT_FALSE(basic.guidance.detour.enabled);
  EXPECT_FALSE(basic.guidance.path.enabled);
  EXPECT_FALSE(basic.warm_start.motion_primitives);
  EXPECT_FALSE(basic.fallback.motion_primitives);
  EXPECT_TRUE(guided.guidance.route.enabled);
  EXPECT_TRUE(guided.guidance.detour.enabled);
  EXPECT_FALSE(guided.guidance.path.enabled);  // raw readings: see controller_factory.cpp
  EXPECT_TRUE(guided.warm_start.motion_primitives);
  EXPECT_TRUE(guided.fallback.motion_primitives);
}

TEST(ControllerConfig, PathGuideKeysAreReadAndChecked) {
  const PathGuideOptions defaults = load({}).controller.mpc.guidance.path;
  EXPECT_TRUE(defaults.enabled);
  EXPECT_EQ(defaults.window.block_slots, PathWindowOptions().block_slots);  // no scenario sets it
  EXPECT_EQ(defaults.window.relative_tolerance, PathWindowOptions().relative_tolerance);  // no scenario sets it
  EXPECT_EQ(defaults.window.constraint_stride_slots, PathWindowOptions().constraint_stride_slots);
  EXPECT_TRUE(defaults.feed_forward);
  EXPECT_TRUE(defaults.interval_slots_in_windows_only);
  EXPECT_EQ(defaults.interval_slots, (std::vector<int>{5, 5, 5, 5, 10}));  // the scenario's; the code's is empty
  const PathGuideOptions set =
      load({"controller.mpc.path.enabled=false", "controller.mpc.path.lead_s=0.8",
            "controller.mpc.path.feed_forward=false", "controller.mpc.path.interval_slots_in_windows_only=false",
            "controller.mpc.path.block_slots=4", "controller.mpc.path.near_m=0.3",
            "controller.mpc.path.relative_tolerance=1e-9", "controller.mpc.path.constraint_stride_slots=1"})
          .controller.mpc.guidance.path;
  EXPECT_FALSE(set.enabled);
  EXPECT_FALSE(set.feed_forward);
  EXPECT_FALSE(set.interval_slots_in_windows_only);
  EXPECT_EQ(set.lead_s, 0.8);
  EXPECT_EQ(set.window.block_slots, 4);
  EXPECT_EQ(set.window.near_m, 0.3);
  EXPECT_EQ(set.window.relative_tolerance, 1e-9);
  EXPECT_EQ(set.window.constraint_stride_slots, 1);
  EXPECT_EQ(rejectedKey({"controller.mpc.path.constraint_stride_slots=0"}),
            "controller.mpc.path.constraint_stride_slots");
  EXPECT_EQ(rejectedKey({"controller.mpc.path.interval_slots_in_windows_only=sometimes"}),
            "controller.mpc.path.interval_slots_in_windows_only");
  EXPECT_EQ(rejectedKey({"controller.mpc.path.relative_tolerance=0"}), "controller.mpc.path.relative_tolerance");
  EXPECT_EQ(rejectedKey({"controller.mpc.path.block_slots=0"}), "controller.mpc.path.block_slots");
  EXPECT_EQ(load({"controller.mpc.path.interval_slots=8"}).controller.mpc.guidance.path.interval_slots,
            (std::vector<int>{8}));
  EXPECT_EQ(rejectedKey({"controller.mpc.path.interval_slots=[5,0]"}), "controller.mpc.path.interval_slots");
  // 50 slots between nodes let robot and obstacle close in by 0.375 m, more than the 0.20 m band
  EXPECT_EQ(rejectedKey({"controller.mpc.path.interval_slots=50"}), "controller.mpc.path.interval_slots");
  // last round's key names its replacement
  EXPECT_EQ(rejectedKey({"controller.mpc.path.max_interval_slots=10"}), "controller.mpc.path.max_interval_slots");
  EXPECT_EQ(rejectedKey({"controller.mpc.path.replan_deviation_m=-0.1"}), "controller.mpc.path.replan_deviation_m");
  EXPECT_EQ(rejectedKey({"controller.mpc.path.enabled=sometimes"}), "controller.mpc.path.enabled");
  EXPECT_EQ(rejectedKey({"controller.mpc.path.lookahead_s=3"}), "controller.mpc.path.lookahead_s");
}

TEST(ControllerConfig, BaselineEstimatorChoice) {
  EXPECT_EQ(load({}).controller.baseline_estimator, BaselineEstimator::kRaw);
  EXPECT_EQ(load({"controller.baseline_estimator=ekf"}).controller.baseline_estimator, BaselineEstimator::kEkf);
  EXPECT_EQ(rejectedKey({"controller.baseline_estimator=kalman"}), "controller.baseline_estimator");
}

TEST(ControllerConfig, EveryComponentSharesTheRobotsLimitsAndTheHorizon) {
  const ScenarioConfig c = load({"robot.max_speed_mps=0.8", "robot.max_yaw_rate_dps=90",
                                 "controller.mpc.horizon_slots=50",
                                 "controller.mpc.interval_slots=10", "ts_ms=5"});
  const PidOptions& pid = c.controller.pid;
  const LqrOptions& lqr = c.controller.lqr;
  EXPECT_EQ(pid.sequence_length, 50);
  EXPECT_EQ(lqr.horizon_slots, 50);
  EXPECT_DOUBLE_EQ(c.robot.limits.max_speed, 0.8);
  EXPECT_DOUBLE_EQ(c.robot.limits.max_yaw_rate, degToRad(90.0));
  for (const InputLimits& limits : {pid.limits, lqr.limits, c.controller.mpc.limits, c.actuator.limits}) {
    EXPECT_EQ(limits.max_speed, c.robot.limits.max_speed);
    EXPECT_EQ(limits.max_yaw_rate, c.robot.limits.max_yaw_rate);
  }
  EXPECT_DOUBLE_EQ(pid.ts_s, 0.005);
  EXPECT_DOUBLE_EQ(lqr.ts_s, 0.005);
}

TEST(ControllerConfig, ReadsPidAndLqrSections) {
  const ScenarioConfig c = load({"controller.pid.distance_gains=[1.5, 0.25, 0.1]",
                                 "controller.pid.heading_gains=[2, 0, 0.05]", "controller.pid.derivative_filter_s=0.1",
                                 "controller.lqr.horizon_slots=40", "controller.lqr.state_weights=[1, 2, 3]",
                                 "controller.lqr.input_weights=[0.1, 0.2]", "controller.lqr.terminal_weights=[4, 5, 6]"});
  const PidOptions& pid = c.controller.pid;
  EXPECT_DOUBLE_EQ(pid.distance.kp, 1.5);
  EXPECT_DOUBLE_EQ(pid.distance.ki, 0.25);
  EXPECT_DOUBLE_EQ(pid.distance.kd, 0.1);
  EXPECT_DOUBLE_EQ(pid.heading.kp, 2.0);
  EXPECT_DOUBLE_EQ(pid.heading.kd, 0.05);
  EXPECT_DOUBLE_EQ(pid.derivative_filter_s, 0.1);
  const LqrOptions& lqr = c.controller.lqr;
  EXPECT_EQ(lqr.horizon_slots, 40);
  EXPECT_EQ(lqr.state_weights, (std::array<double, 3>{1, 2, 3}));
  EXPECT_EQ(lqr.input_weights, (std::array<double, 2>{0.1, 0.2}));
  EXPECT_EQ(lqr.terminal_weights, (std::array<double, 3>{4, 5, 6}));
}

TEST(ControllerConfig, RejectsBadBaselineKeys) {
  EXPECT_EQ(rejectedKey({"controller.pid.kp=1"}), "controller.pid.kp");  // unknown key
  EXPECT_EQ(rejectedKey({"controller.pid.distance_gains=[1, 2]"}), "controller.pid.distance_gains");
  EXPECT_EQ(rejectedKey({"controller.pid.heading_gains=[1, -0.5, 0]"}), "controller.pid.heading_gains[1]");
  EXPECT_EQ(rejectedKey({"controller.pid.derivative_filter_s=fast"}), "controller.pid.derivative_filter_s");
  EXPECT_EQ(rejectedKey({"controller.lqr.horizon_slots=0"}), "controller.lqr.horizon_slots");
  EXPECT_EQ(rejectedKey({"controller.lqr.input_weights=[0.5, 0]"}), "controller.lqr.input_weights[1]");
  EXPECT_EQ(rejectedKey({"controller.lqr.state_weights=[1, 1, -1]"}), "controller.lqr.state_weights[2]");
  EXPECT_EQ(rejectedKey({"controller.lqr.gain=3"}), "controller.lqr.gain");
}

}  // namespace
}  // namespace ugv
