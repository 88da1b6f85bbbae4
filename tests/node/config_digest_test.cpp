// A digest per top-level key names where two configurations differ: another
// seed is "seed" alone, another --set of a controller key is "controller"
// alone, the same configuration however written differs nowhere.
#include <gtest/gtest.h>

#include "node/config_digest.hpp"
#include "node/node_options.hpp"

namespace ugv {
namespace {

const std::string kCircle = std::string(UGV_SOURCE_DIR) + "/deploy/scenarios/circle.yaml";

ConfigDigests digestsOf(const std::vector<std::string>& sets, std::optional<std::uint64_t> seed = std::nullopt) {
  return configDigests(loadScenario(ScenarioArgs{{kCircle}, sets, seed}).effective_yaml);
}

TEST(ConfigDigest, OneDigestPerTopLevelKeyInTheTextsOrder) {
  const ConfigDigests digests = configDigests("seed: 1\nrun:\n  mode: lockstep\nduration_s: 5\n");
  ASSERT_EQ(digests.size(), 3u);
  EXPECT_EQ(digests[0].key, "seed");
  EXPECT_EQ(digests[1].key, "run");
  EXPECT_EQ(digests[2].key, "duration_s");
  EXPECT_NE(digests[0].digest, digests[2].digest);
  EXPECT_THROW(configDigests("- a\n- b\n"), std::invalid_argument);
}

TEST(ConfigDigest, AnotherSeedDiffersInTheSeedAlone) {
  EXPECT_EQ(differingKeys(digestsOf({}), digestsOf({}, 7)), std::vector<std::string>{"seed"});
}

TEST(ConfigDigest, AnotherSetDiffersInItsTopLevelKeyAlone) {
  const ConfigDigests base = digestsOf({});
  EXPECT_EQ(differingKeys(base, digestsOf({"controller.algorithm=pid"})), std::vector<std::string>{"controller"});
  EXPECT_EQ(differingKeys(base, digestsOf({"duration_s=7", "run.peer_timeout_s=4"})),
            (std::vector<std::string>{"duration_s", "run"}));
  EXPECT_TRUE(differingKeys(base, digestsOf({})).empty());
  // An explicit default is the default.
  EXPECT_TRUE(differingKeys(base, digestsOf({"channel.controller_to_actuator.block_length=100"})).empty());
}

TEST(ConfigDigest, AKeyOnlyOneSideHasDiffers) {
  const ConfigDigests a = configDigests("seed: 1\nname: a\n");
  const ConfigDigests b = configDigests("seed: 1\nrun: {mode: realtime}\n");
  EXPECT_EQ(differingKeys(a, b), (std::vector<std::string>{"name", "run"}));
}

}  // namespace
}  // namespace ugv
