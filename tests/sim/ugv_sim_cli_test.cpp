// ugv_sim as a user runs it: the files it writes, byte-identical reruns, and
// exit status 2 with a one-line message for a bad configuration.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/sim/cli_support.hpp"

namespace {

using namespace ugv::test;

TEST(UgvSimCli, RerunWithSameSeedIsByteIdentical) {
  const std::string a = freshDir("a"), b = freshDir("b");
  const std::string args = "--config " + kScenarios + "eight.yaml --set duration_s=1.5 --seed 7 --log-level warn";
  ASSERT_EQ(run(args + " --out " + a).exit_code, 0);
  ASSERT_EQ(run(args + " --out " + b).exit_code, 0);
  const std::string first = slurp(a + "/trajectory.csv");
  EXPECT_EQ(std::count(first.begin(), first.end(), '\n'), 151);  // header + 150 slots
  EXPECT_EQ(first, slurp(b + "/trajectory.csv"));
  EXPECT_EQ(slurp(a + "/predictions.csv"), slurp(b + "/predictions.csv"));
}

TEST(UgvSimCli, PredictionsHoldTheMpcNodesOfEveryPlannedSlot) {
  const std::string dir = freshDir("predictions");
  ASSERT_EQ(run("--config " + kScenarios + "circle.yaml --set duration_s=0.5 --log-level warn --out " + dir).exit_code,
            0);
  // The MPC holds the vehicle (status "held", no plan) until its first
  // reading; from then on it plans every slot.
  const std::string trajectory = slurp(dir + "/trajectory.csv");
  int held = 0;
  for (std::size_t at = trajectory.find(",held,"); at != std::string::npos; at = trajectory.find(",held,", at + 1)) {
    ++held;
  }
  EXPECT_LE(held, 6);  // the first reading arrives within max_delay (5 slots) unless lost
  std::ifstream in(dir + "/predictions.csv");
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "slot,node,x,y");
  // circle.yaml: no path window is in force in the first 0.5 s (the first
  // look is adopted 1 s after it), so the MPC solves over its own grid, the
  // default [5, 5, 10, 20 x 4]: 7 intervals and 8 nodes per slot; node 0 is
  // the estimate the decision started from: near the start pose (5, 0),
  // within 0.3 m plus what the robot can have driven by then (1 m/s).
  constexpr int kNodes = 8;
  int rows = 0;
  while (std::getline(in, line)) {
    int slot = -1, node = -1;
    double x = 0, y = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%d,%d,%lf,%lf", &slot, &node, &x, &y), 4) << line;
    EXPECT_EQ(slot, held + rows / kNodes) << line;
    EXPECT_EQ(node, rows % kNodes) << line;
    if (node == 0) {
      EXPECT_LT(std::hypot(x - 5.0, y), 0.3 + 1.0 * 0.01 * slot) << line;
    }
    ++rows;
  }
  EXPECT_EQ(rows, (50 - held) * kNodes);
}

TEST(UgvSimCli, WritesMetricsWithTheDocumentedKeys) {
  const std::string dir = freshDir("metrics");
  ASSERT_EQ(run("--config " + kScenarios + "circle.yaml --set duration_s=1 --log-level warn --out " + dir).exit_code,
            0);
  const YAML::Node m = YAML::LoadFile(dir + "/metrics.yaml");
  for (const char* key : {"mean_position_error_m", "mean_heading_error_deg", "steady_state_position_error_m",
                          "steady_state_heading_error_deg"}) {
    EXPECT_TRUE(m["tracking"][key].IsScalar()) << key;
  }
  EXPECT_TRUE(m["safety"]["min_clearance_m"].IsScalar());
  EXPECT_EQ(m["safety"]["collisions"].as<int>(), 0);
  EXPECT_TRUE(m["estimation"]["position_rmse_m"].IsScalar());
  for (const char* key : {"median", "p95", "p99", "max"}) EXPECT_TRUE(m["controller"]["solve_ms"][key].IsScalar());
  EXPECT_TRUE(m["controller"]["solver_fallbacks"].IsScalar());
  for (const char* link : {"sensor_to_controller", "controller_to_actuator"}) {
    EXPECT_EQ(m["channel"][link]["packets"].as<int>(), 100) << link;
    for (const char* key : {"dropped", "packet_error_rate", "mean_delay_slots"}) {
      EXPECT_TRUE(m["channel"][link][key].IsScalar()) << link << "." << key;
    }
  }
  EXPECT_TRUE(m["actuator"]["safe_stop_slots"].IsScalar());
  EXPECT_EQ(m["run"]["slots"].as<int>(), 100);
  EXPECT_EQ(m["run"]["seed"].as<int>(), 1);
  EXPECT_TRUE(std::filesystem::exists(dir + "/timing.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/obstacles.csv"));
}

TEST(UgvSimCli, BadConfigExitsTwoNamingFileAndKey) {
  const std::string circle = kScenarios + "circle.yaml";
  struct Case {
    std::string args, must_mention;
  } cases[] = {
      {"--config " + circle + " --set channel.sensor_to_controller.snr_db=loud", "channel.sensor_to_controller.snr_db"},
      {"--config " + circle + " --set controller.mpc.horizon=5", "controller.mpc.horizon"},
      {"--config " + circle + " --set noise.range_std_m=-0.1", "noise.range_std_m"},
      {"--config /no/such/file.yaml", "/no/such/file.yaml"},
  };
  for (const Case& c : cases) {
    const Outcome outcome = run(c.args + " --out " + freshDir("bad"));
    EXPECT_EQ(outcome.exit_code, 2) << c.args << "\n" << outcome.output;
    EXPECT_NE(outcome.output.find(c.must_mention), std::string::npos) << outcome.output;
    EXPECT_EQ(outcome.output.find("terminate"), std::string::npos) << outcome.output;
    EXPECT_EQ(std::count(outcome.output.begin(), outcome.output.end(), '\n'), 1) << outcome.output;
  }
}

}  // namespace
