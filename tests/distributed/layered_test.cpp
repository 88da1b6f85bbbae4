// A distributed lock-step run of layered files: every process writes the
// same config.yaml, ugv_merge needs nothing but the run folder, and the
// merged trajectory equals ugv_sim's, which config.yaml reproduces too.
#include <gtest/gtest.h>

#include "tests/distributed/harness.hpp"

namespace ugv {
namespace {

using namespace std::chrono_literals;
using test::Children;

TEST(LayeredLockstep, MergesFromItsOwnConfigYamlAndEqualsSim) {
  const std::string dir = test::freshDir("layered");
  const std::vector<std::string> scenario = {"--config", test::scenario("point_stabilization"), "--config",
                                             std::string(UGV_SOURCE_DIR) + "/deploy/channels/gilbert_elliott.yaml",
                                             "--set", "duration_s=3", "--seed", "3"};
  const int domain = test::claimDomain();
  Children children;
  for (const std::string& role : test::kRoles) {
    std::vector<std::string> args = scenario;
    args.insert(args.end(), {"--domain", std::to_string(domain), "--out", dir});
    children.launch(role, test::binary("ugv_" + role), args, dir + "/" + role + ".log");
  }
  std::vector<std::string> sim = scenario;
  sim.insert(sim.end(), {"--out", dir + "/sim", "--log-level", "warn"});
  ASSERT_EQ(test::runToEnd(test::binary("ugv_sim"), sim, dir + "/sim.log"), 0) << test::readText(dir + "/sim.log");
  for (const std::string& role : test::kRoles) {
    ASSERT_EQ(children.wait(role, 60s), 0) << role << ":\n" << test::readText(dir + "/" + role + ".log");
  }
  const std::string config = test::readText(dir + "/config.yaml");
  EXPECT_EQ(config, test::readText(dir + "/sim/config.yaml"));
  ASSERT_EQ(test::runToEnd(test::binary("ugv_merge"), {"--run", dir}, dir + "/merge.log"), 0)
      << test::readText(dir + "/merge.log");
  EXPECT_TRUE(test::readText(dir + "/trajectory.csv") == test::readText(dir + "/sim/trajectory.csv"));
  EXPECT_EQ(test::readText(dir + "/config.yaml"), config);  // the merge rewrote the same file
  ASSERT_EQ(test::runToEnd(test::binary("ugv_sim"), {"--config", dir + "/config.yaml", "--out", dir + "/again"},
                           dir + "/again.log"),
            0);
  EXPECT_TRUE(test::readText(dir + "/again/trajectory.csv") == test::readText(dir + "/sim/trajectory.csv"));
  // Given a configuration that is another run, the merge refuses (exit 2).
  EXPECT_EQ(test::runToEnd(test::binary("ugv_merge"), {"--run", dir, "--seed", "4"}, dir + "/refused.log"), 2);
}

}  // namespace
}  // namespace ugv
