// Lock-step rejoin on loopback: each role killed with SIGKILL mid-run and
// started again at once with the same command (as its systemd unit would)
// rebuilds its state by replaying what its first incarnation recorded, its
// peers wait for it, every process exits 0 and the merged trajectory.csv is
// ugv_sim's byte for byte. With the PID controller the run takes a few
// seconds; netns.restart_* run the MPC over four network namespaces.
#include <gtest/gtest.h>

#include <signal.h>

#include "node/node_stats.hpp"
#include "tests/distributed/harness.hpp"

namespace ugv {
namespace {

using namespace std::chrono_literals;

class Rejoin : public ::testing::TestWithParam<std::string> {};

TEST_P(Rejoin, ARoleKilledAndRestartedAtOnceRejoinsAndTheRunIsSims) {
  const std::string victim = GetParam();
  const std::string dir = test::freshDir("rejoin_" + victim);
  const std::vector<std::string> sets = {"duration_s=20", "controller.algorithm=pid"};
  const std::string part = dir + "/" + (victim == "channel" ? "channel_c2a" : victim) + ".csv";
  const int domain = test::claimDomain();
  test::Children children;
  test::startRoles(children, test::kRoles, "circle", sets, domain, dir);
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (test::rowsIn(part) < 700 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(1ms);
  children.signal(victim, SIGKILL);
  ASSERT_EQ(children.wait(victim, 5s), 128 + SIGKILL);
  const long killed_at = test::rowsIn(part);
  ASSERT_LT(killed_at, 2000) << "the run ended before the kill";
  std::vector<std::string> args = test::scenarioArgs("circle", sets);
  args.insert(args.end(), {"--domain", std::to_string(domain), "--out", dir});
  children.launch(victim, test::binary("ugv_" + victim), args, dir + "/" + victim + ".2.log");
  for (const std::string& role : test::kRoles) {
    EXPECT_EQ(children.wait(role, 60s), 0) << role << ":\n" << test::readText(dir + "/" + role + ".log");
  }
  const NodeStats second = readNodeStats(dir + "/" + victim + ".2.stats.yaml");
  EXPECT_GE(second.counters.at("replayed_slots"), killed_at) << "every finished slot is replayed";
  EXPECT_LE(second.counters.at("replayed_slots"), killed_at + 1);

  std::vector<std::string> sim = test::scenarioArgs("circle", sets);
  sim.insert(sim.end(), {"--out", dir + "/sim", "--log-level", "warn"});
  ASSERT_EQ(test::runToEnd(test::binary("ugv_sim"), sim, dir + "/sim.log"), 0);
  std::vector<std::string> merge = test::scenarioArgs("circle", sets);
  merge.insert(merge.end(), {"--run", dir});
  ASSERT_EQ(test::runToEnd(test::binary("ugv_merge"), merge, dir + "/merge.log"), 0) << test::readText(dir + "/merge.log");
  EXPECT_TRUE(test::readText(dir + "/trajectory.csv") == test::readText(dir + "/sim/trajectory.csv"))
      << victim << " killed at slot " << killed_at << ": the merged run is not ugv_sim's";
  EXPECT_NE(test::readText(dir + "/metrics.yaml").find("complete: true"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Lockstep, Rejoin, ::testing::Values("sensor", "channel", "controller", "actuator"));

}  // namespace
}  // namespace ugv
