// The run id is a function of the effective configuration: the same values
// given as layers, as --set or as a run's config.yaml are one run; any
// changed value or seed is another.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "node/node_options.hpp"

namespace ugv {
namespace {

const std::string kDeploy = std::string(UGV_SOURCE_DIR) + "/deploy/";

std::uint64_t idOf(const std::vector<std::string>& files, const std::vector<std::string>& sets = {},
                   std::optional<std::uint64_t> seed = std::nullopt) {
  return scenarioRunId(loadScenario(ScenarioArgs{files, sets, seed}));
}

TEST(RunId, SameConfigurationHoweverWrittenIsOneRun) {
  const std::string point = kDeploy + "scenarios/point_stabilization.yaml";
  const std::uint64_t layered = idOf({point, kDeploy + "channels/paper_worst.yaml"});
  EXPECT_EQ(layered, idOf({point}, {"channel.sensor_to_controller.snr_db=5"}));
  const std::string folder = std::string(UGV_BINARY_DIR) + "/run_id_test";
  std::filesystem::create_directories(folder);
  writeEffectiveConfig(folder, loadScenario(ScenarioArgs{{point, kDeploy + "channels/paper_worst.yaml"}, {}, {}}));
  EXPECT_EQ(layered, idOf({folder + "/config.yaml"}));
  // An explicit default is the default.
  EXPECT_EQ(idOf({point}), idOf({point}, {"channel.controller_to_actuator.block_length=100"}));
}

TEST(RunId, AnyChangedValueOrSeedIsAnotherRun) {
  const std::string point = kDeploy + "scenarios/point_stabilization.yaml";
  const std::uint64_t base = idOf({point});
  EXPECT_NE(base, idOf({point}, {"channel.sensor_to_controller.snr_db=14.999"}));
  EXPECT_NE(base, idOf({point}, {}, 2));
  EXPECT_NE(base, idOf({point, kDeploy + "channels/doppler.yaml"}));
}

}  // namespace
}  // namespace ugv
