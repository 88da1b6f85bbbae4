// Distributed lock-step runs against ugv_sim: byte-identical trajectories
// for each paper scenario, and isolation of two concurrent runs by domain.
#include <gtest/gtest.h>

#include <algorithm>

#include "node/node_stats.hpp"
#include "tests/distributed/harness.hpp"
#include "tests/distributed/run_checks.hpp"

namespace ugv {
namespace {

using namespace std::chrono_literals;
using test::Children;
using test::finishAndMerge;
using test::simTrajectory;

const std::vector<std::string> kShort = {"duration_s=3"};

long rejectedIn(const std::string& dir) {
  long total = 0;
  for (const std::string& role : test::kRoles) total += totalRejected(readNodeStats(dir + "/" + role + ".stats.yaml"));
  return total;
}

class LockstepEqualsSim : public ::testing::TestWithParam<std::string> {};

TEST_P(LockstepEqualsSim, MergedTrajectoryIsByteIdentical) {
  const std::string dir = test::freshDir("equal_" + GetParam());
  Children children;
  test::startRoles(children, test::kRoles, GetParam(), kShort, test::claimDomain(), dir);
  const std::string expected = simTrajectory(GetParam(), kShort, dir);
  ASSERT_TRUE(finishAndMerge(children, GetParam(), kShort, dir));
  ASSERT_EQ(std::count(expected.begin(), expected.end(), '\n'), 301);  // header + 300 slots
  EXPECT_TRUE(test::readText(dir + "/trajectory.csv") == expected) << "trajectory.csv differs from ugv_sim's";
  EXPECT_EQ(rejectedIn(dir), 0);
  EXPECT_NE(test::readText(dir + "/metrics.yaml").find("complete: true"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(PaperScenarios, LockstepEqualsSim,
                         ::testing::Values("circle", "eight", "point_stabilization"));

TEST(Lockstep, TwoConcurrentRunsInDifferentDomainsStayApart) {
  // Same scenario and seed, hence the same run id: only the domain keeps
  // them apart, and any cross-talk would show as refused packets.
  const std::string a = test::freshDir("isolation_a");
  const std::string b = test::freshDir("isolation_b");
  Children children_a, children_b;
  test::startRoles(children_a, test::kRoles, "circle", kShort, test::claimDomain(), a);
  test::startRoles(children_b, test::kRoles, "circle", kShort, test::claimDomain(), b);
  const std::string expected = simTrajectory("circle", kShort, a);
  ASSERT_TRUE(finishAndMerge(children_a, "circle", kShort, a));
  ASSERT_TRUE(finishAndMerge(children_b, "circle", kShort, b));
  EXPECT_TRUE(test::readText(a + "/trajectory.csv") == expected);
  EXPECT_TRUE(test::readText(b + "/trajectory.csv") == expected);
  EXPECT_EQ(rejectedIn(a), 0);
  EXPECT_EQ(rejectedIn(b), 0);
}

}  // namespace
}  // namespace ugv
