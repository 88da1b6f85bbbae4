// Layered configuration: later files override earlier ones key by key,
// errors name the layer that introduced the key, and the expanded effective
// configuration loads back to the same configuration.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/scenario/config_error_support.hpp"
#include "scenario/scenario_config.hpp"

namespace ugv {
namespace {

const std::string kDeploy = std::string(UGV_SOURCE_DIR) + "/deploy/";

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::filesystem::path path = std::filesystem::path(UGV_BINARY_DIR) / "layered_config_test" / name;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path.string();
}

std::string errorOf(const std::vector<std::string>& files, const std::vector<std::string>& overrides = {}) {
  return test::configErrorOf(files, overrides);
}

TEST(LayeredConfig, LaterFilesOverrideKeyByKeyAndReplaceLists) {
  const std::string base = writeTemp("base.yaml",
                                     "duration_s: 2\nchannel:\n  sensor_to_controller: {snr_db: 7, max_delay_ms: 30}\n"
                                     "controller:\n  mpc: {state_weights: [1, 2, 3]}\n"
                                     "obstacles:\n  static: [{x: 1, y: 1, radius_m: 0.1}, {x: 3, y: 3, radius_m: 0.1}]\n");
  const std::string top = writeTemp("top.yaml",
                                    "channel:\n  sensor_to_controller: {snr_db: 9}\n"
                                    "controller:\n  mpc: {state_weights: [4, 5, 6]}\n"
                                    "obstacles:\n  static: [{x: 2, y: 2, radius_m: 0.2}]\n");
  const ScenarioConfig c = loadScenario(std::vector<std::string>{base, top});
  EXPECT_EQ(c.sensor_to_controller.snr_db, 9.0);          // the later file's
  EXPECT_EQ(c.sensor_to_controller.max_delay_slots, 3);  // kept from the earlier one
  EXPECT_EQ(c.duration_s, 2.0);
  EXPECT_EQ(c.controller.mpc.problem.weights.state, (std::array<double, 3>{4, 5, 6}));
  ASSERT_EQ(c.obstacles.size(), 1u);  // lists are replaced, not merged
  EXPECT_EQ(c.obstacles[0].x, 2.0);
  EXPECT_EQ(c.name, "base");  // the first file's stem
  // --set comes after every file.
  EXPECT_EQ(loadScenario(std::vector<std::string>{base, top}, {"channel.sensor_to_controller.snr_db=11"})
                .sensor_to_controller.snr_db,
            11.0);
}

TEST(LayeredConfig, ChannelFileTakesEffectOnAScenario) {
  const ScenarioConfig c = loadScenario(std::vector<std::string>{kDeploy + "scenarios/point_stabilization.yaml",
                                                                 kDeploy + "channels/paper_worst.yaml"});
  EXPECT_EQ(c.sensor_to_controller.snr_db, 5.0);
  EXPECT_EQ(c.sensor_to_controller.max_delay_slots, 5);
  EXPECT_EQ(c.name, "point_stabilization");
  const ScenarioConfig ge = loadScenario(std::vector<std::string>{kDeploy + "scenarios/point_stabilization.yaml",
                                                                  kDeploy + "channels/gilbert_elliott.yaml"});
  EXPECT_EQ(ge.sensor_to_controller.loss_model, LossModel::kGilbertElliott);
  EXPECT_EQ(ge.sensor_to_controller.gilbert_elliott.loss_bad, 0.85);
  EXPECT_EQ(ge.controller_to_actuator.loss_model, LossModel::kPaper);
}

TEST(LayeredConfig, ErrorsNameTheLayerThatIntroducedTheKey) {
  const std::string base = writeTemp("ok.yaml", "duration_s: 2\nchannel: {sensor_to_controller: {snr_db: 7}}\n");
  const std::string bad = writeTemp("misspelt.yaml", "channel: {sensor_to_controller: {snr_dbb: 9}}\n");
  const std::string message = errorOf({base, bad});
  EXPECT_NE(message.find(bad), std::string::npos) << message;
  EXPECT_NE(message.find("channel.sensor_to_controller.snr_dbb"), std::string::npos) << message;
  EXPECT_NE(message.find("unknown key"), std::string::npos) << message;
  // A bad value set by the first layer and left alone by the second names the first.
  const std::string bad_value = writeTemp("bad_value.yaml", "duration_s: -2\n");
  const std::string other = writeTemp("other.yaml", "ts_ms: 10\n");
  const std::string first = errorOf({bad_value, other});
  EXPECT_EQ(first.rfind(bad_value + ": key 'duration_s'", 0), 0u) << first;
  const std::string list = writeTemp("list_layer.yaml", "- 1\n");
  EXPECT_NE(errorOf({base, list}).find(list), std::string::npos);
  EXPECT_NE(errorOf({base}, {"seed=x"}).find("(--set seed=x)"), std::string::npos);
}

TEST(LayeredConfig, ExpandedConfigurationLoadsBackToTheSameOne) {
  for (const char* name : {"circle", "eight", "point_stabilization"}) {
    for (const char* channel : {"paper_nominal", "paper_worst", "gilbert_elliott", "doppler", "trace"}) {
      const ScenarioConfig c = loadScenario(
          std::vector<std::string>{kDeploy + "scenarios/" + name + ".yaml", kDeploy + "channels/" + channel + ".yaml"},
          {"controller.mpc.state_weights=[0.1, 0.7, 1e-5]"}, 77);
      const std::string reloaded_file = writeTemp(std::string(name) + "_" + channel + ".yaml", c.effective_yaml);
      const ScenarioConfig again = loadScenario(reloaded_file);
      EXPECT_EQ(again.effective_yaml, c.effective_yaml) << name << " + " << channel;
      EXPECT_EQ(again.seed, 77u);
      EXPECT_EQ(again.name, name);
      EXPECT_EQ(again.controller.mpc.problem.weights.state, c.controller.mpc.problem.weights.state);
      EXPECT_EQ(again.sensor_to_controller.trace.size(), c.sensor_to_controller.trace.size());
      EXPECT_EQ(again.controller.mpc.limits.max_yaw_rate, c.controller.mpc.limits.max_yaw_rate);  // via degrees, bit for bit
      EXPECT_EQ(again.plant.initial_pose.theta, c.plant.initial_pose.theta);
    }
  }
}

}  // namespace
}  // namespace ugv
