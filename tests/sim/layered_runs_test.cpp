// ugv_sim with layered configurations: a channel file layered on a scenario
// takes effect, config.yaml reruns the run byte for byte, a replayed trace
// is what trajectory.csv shows, and bad layers exit 2 naming their file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/sim/cli_support.hpp"

namespace {

using namespace ugv::test;

const std::string kDeploy = std::string(UGV_SOURCE_DIR) + "/deploy/";
const std::string kPoint = kScenarios + "point_stabilization.yaml";

/// ugv_sim quietly; its exit status, its output in `output`.
int sim(const std::string& args, std::string* output = nullptr) {
  const Outcome outcome = run(args + " --log-level warn");
  if (output) *output = outcome.output;
  return outcome.exit_code;
}

/// A fresh folder for files of the test itself.
std::string workDir(const std::string& name) {
  const std::string dir = freshDir("layered_" + name);
  std::filesystem::create_directories(dir);
  return dir;
}

/// The cells of `column` in a CSV file, as text.
std::vector<std::string> column(const std::string& path, const std::string& name) {
  std::istringstream in(slurp(path));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream cells(line); std::getline(cells, line, ',');) header.push_back(line);
  const auto index = std::find(header.begin(), header.end(), name) - header.begin();
  std::vector<std::string> values;
  for (std::string row; std::getline(in, row);) {
    std::stringstream cells(row);
    std::string cell;
    for (long i = 0; i <= index; ++i) std::getline(cells, cell, ',');
    values.push_back(cell);
  }
  return values;
}

TEST(LayeredRuns, ASecondConfigFileTakesItsKeysAndConfigYamlRerunsTheRun) {
  for (const char* channel : {"paper_worst", "gilbert_elliott", "doppler"}) {
    const std::string a = workDir(std::string(channel) + "_a"), b = workDir(std::string(channel) + "_b");
    const std::string layered = "--config " + kPoint + " --config " + kDeploy + "channels/" + channel +
                                ".yaml --set duration_s=3 --seed 4";
    ASSERT_EQ(sim(layered + " --out " + a), 0) << channel;
    const std::string config = slurp(a + "/config.yaml");
    const std::string expected = std::string(channel) == "paper_worst"       ? "snr_db: 5\n"
                                 : std::string(channel) == "gilbert_elliott" ? "loss_model: gilbert_elliott\n"
                                                                             : "doppler_hz: 2\n";
    EXPECT_NE(config.find(expected), std::string::npos) << config;
    EXPECT_NE(config.find("seed: 4\n"), std::string::npos);
    ASSERT_EQ(sim("--config " + a + "/config.yaml --out " + b), 0) << channel;
    EXPECT_EQ(slurp(a + "/trajectory.csv"), slurp(b + "/trajectory.csv")) << channel;
    EXPECT_EQ(slurp(a + "/predictions.csv"), slurp(b + "/predictions.csv")) << channel;
    EXPECT_EQ(slurp(a + "/config.yaml"), slurp(b + "/config.yaml")) << channel;
  }
  // The layer changed the run: at 5 dB S->C loses more than at the scenario's 15 dB.
  const std::string nominal = workDir("nominal");
  ASSERT_EQ(sim("--config " + kPoint + " --set duration_s=3 --seed 4 --out " + nominal), 0);
  const auto lost = [](const std::string& folder) {
    const std::vector<std::string> cells = column(folder + "/trajectory.csv", "s2c_dropped");
    return std::count(cells.begin(), cells.end(), "1");
  };
  EXPECT_GT(lost(std::string(UGV_BINARY_DIR) + "/cli_test_layered_paper_worst_a"), lost(nominal) + 100);
}

TEST(LayeredRuns, TheTraceIsWhatTrajectoryCsvShows) {
  const std::string dir = workDir("trace");
  const std::string trace = dir + "/link.csv";
  // 7 packets with drops and delays up to 6 slots (beyond the default 5: tau_max follows the trace).
  std::ofstream(trace) << "dropped,delay_slots\n0,2\n1,0\n1,3\n0,6\n0,0\n1,\n0,1\n";
  std::ofstream(dir + "/layer.yaml") << "channel:\n  controller_to_actuator: {loss_model: trace, trace_file: link.csv}\n";
  ASSERT_EQ(sim("--config " + kPoint + " --config " + dir + "/layer.yaml --set duration_s=0.5 --out " + dir + "/run"),
            0);
  const std::vector<std::string> dropped = column(dir + "/run/trajectory.csv", "c2a_dropped");
  const std::vector<std::string> delay = column(dir + "/run/trajectory.csv", "c2a_delay");
  const std::vector<std::pair<std::string, std::string>> rows = {{"0", "2"}, {"1", "0"}, {"1", "3"}, {"0", "6"},
                                                                 {"0", "0"}, {"1", "0"}, {"0", "1"}};
  ASSERT_EQ(dropped.size(), 50u);
  for (std::size_t k = 0; k < dropped.size(); ++k) {
    EXPECT_EQ(dropped[k], rows[k % rows.size()].first) << "slot " << k;
    EXPECT_EQ(delay[k], rows[k % rows.size()].second) << "slot " << k;
  }
}

TEST(LayeredRuns, BadLayersExitTwoNamingTheirFile) {
  const std::string dir = workDir("bad");
  std::ofstream(dir + "/typo.yaml") << "channel: {sensor_to_controller: {loss_modle: paper}}\n";
  std::ofstream(dir + "/bad_trace.yaml") << "channel: {sensor_to_controller: {loss_model: trace, trace_file: t.csv}}\n";
  std::ofstream(dir + "/t.csv") << "dropped,delay_slots\n0,1\n0,-4\n";
  std::string output;
  EXPECT_EQ(sim("--config " + kPoint + " --config " + dir + "/typo.yaml --out " + dir + "/o", &output), 2);
  EXPECT_NE(output.find(dir + "/typo.yaml: key 'channel.sensor_to_controller.loss_modle': unknown key"),
            std::string::npos)
      << output;
  EXPECT_EQ(sim("--config " + kPoint + " --config " + dir + "/bad_trace.yaml --out " + dir + "/o", &output), 2);
  EXPECT_NE(output.find(dir + "/t.csv"), std::string::npos) << output;
  EXPECT_NE(output.find("line 3: expected delay_slots"), std::string::npos) << output;
}

}  // namespace
