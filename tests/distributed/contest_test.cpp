// The default (unsecured) profile cannot tell who is who, so it must fail
// loudly when a role is claimed twice: an outside participant knowing the run
// id claims a role before the launcher's process does, or while the run is
// under way. deploy/run_scenario.sh must then end with exit 5, merge the
// finished slots and flag dds.role_contested in metrics.yaml; in real time
// the actuator stops safely for the rest of the run.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <thread>

#include "common/dds/endpoints.hpp"
#include "node/node_options.hpp"
#include "node/node_stats.hpp"
#include "tests/distributed/harness.hpp"
#include "tests/distributed/status_watch.hpp"

namespace ugv {
namespace {

using namespace std::chrono_literals;

/// An outside participant announcing `role` on that role's status topic
/// every 100 ms (as a process would) from start() until it is destroyed.
class Claimant {
 public:
  Claimant(int domain, std::uint64_t run_id, const std::string& role)
      : participant_(test::loopbackParticipant(domain)),
        watch_(participant_),
        out_(participant_, statusTopic(knownRole(role)->identity)),
        run_id_(run_id),
        role_(role) {}
  ~Claimant() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

  bool waitUntilRunning(std::chrono::seconds timeout) { return watch_.waitUntilRunning(timeout); }
  void start() {
    thread_ = std::thread([this] {
      for (std::uint32_t sequence = 1; !stop_; ++sequence, std::this_thread::sleep_for(100ms)) {
        out_.write(test::claimOf(role_, run_id_, sequence));
      }
    });
  }

 private:
  DdsParticipant participant_;
  test::StatusWatch watch_;
  Writer<ugv_msgs::PeerStatus> out_;
  std::uint64_t run_id_;
  std::string role_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

struct ContestedRun {
  int exit_code = -1;
  std::string metrics;
  std::string dir;
};

/// deploy/run_scenario.sh on circle with `sets`, the claimant (of `role`)
/// claiming from before the processes start, or once they all run.
ContestedRun runContested(const std::string& name, const std::vector<std::string>& sets, const std::string& role,
                          bool before_start) {
  ::setenv("UGV_BUILD_DIR", UGV_BINARY_DIR, 1);
  ContestedRun run;
  run.dir = test::freshDir(name);
  const int domain = test::claimDomain();
  const ScenarioArgs args{{test::scenario("circle")}, sets, std::nullopt};
  Claimant claimant(domain, scenarioRunId(loadScenario(args)), role);
  if (before_start) {
    claimant.start();
    std::this_thread::sleep_for(500ms);
  }
  std::vector<std::string> command{std::string(UGV_SOURCE_DIR) + "/deploy/run_scenario.sh", test::scenario("circle"),
                                   "--domain", std::to_string(domain), "--out", run.dir};
  for (const std::string& s : sets) command.insert(command.end(), {"--set", s});
  test::Children launcher;
  launcher.launch("run_scenario", "/bin/bash", command, run.dir + "/run_scenario.log");
  if (!before_start) {
    EXPECT_TRUE(claimant.waitUntilRunning(30s));
    std::this_thread::sleep_for(500ms);
    claimant.start();
  }
  run.exit_code = launcher.wait("run_scenario", 90s).value_or(-1);
  run.metrics = test::readText(run.dir + "/metrics.yaml");
  return run;
}

TEST(Contest, AClaimBeforeTheLaunchersControllerFailsTheRun) {
  const ContestedRun run = runContested("contest_before", {"duration_s=5"}, "controller", true);
  EXPECT_EQ(run.exit_code, 5) << test::readText(run.dir + "/run_scenario.log");
  EXPECT_NE(run.metrics.find("role_contested: true"), std::string::npos) << run.metrics;
  const NodeStats controller = readNodeStats(run.dir + "/controller.stats.yaml");
  EXPECT_EQ(controller.exit_code, 5);
  EXPECT_NE(controller.outcome.find("this process's own role"), std::string::npos) << controller.outcome;
  EXPECT_LT(readNodeStats(run.dir + "/actuator.stats.yaml").slots, 500) << "the run went on";
}

TEST(Contest, ASecondClaimMidRunEndsTheRun) {
  // Long enough that the claim lands mid-run on a fast host: a PID run in
  // lock-step does some 3000 slots/s, and 30 s of them once ended before
  // the claim; the contest ends the run at once, so the length costs nothing.
  const ContestedRun run = runContested("contest_mid_run", {"duration_s=600", "controller.algorithm=pid"},
                                        "actuator", false);
  EXPECT_EQ(run.exit_code, 5) << test::readText(run.dir + "/run_scenario.log");
  EXPECT_NE(run.metrics.find("role_contested: true"), std::string::npos) << run.metrics;
  EXPECT_NE(run.metrics.find("complete: false"), std::string::npos) << run.metrics;
  for (const std::string& role : test::kRoles) {
    const NodeStats stats = readNodeStats(run.dir + "/" + role + ".stats.yaml");
    EXPECT_EQ(stats.exit_code, 5) << role << ": " << stats.outcome;
    EXPECT_TRUE(stats.role_contested) << role;
  }
}

TEST(RealtimeContest, TheActuatorStopsSafelyAndTheRunIsFlagged) {
  const ContestedRun run =
      runContested("contest_realtime", {"duration_s=4", "run.mode=realtime"}, "controller", false);
  EXPECT_EQ(run.exit_code, 5) << test::readText(run.dir + "/run_scenario.log");
  EXPECT_NE(run.metrics.find("role_contested: true"), std::string::npos) << run.metrics;
  const NodeStats actuator = readNodeStats(run.dir + "/actuator.stats.yaml");
  EXPECT_EQ(actuator.slots, 400) << "real time runs to the end";
  // Contested about 0.5 s after the start: most of the 400 slots are stops.
  EXPECT_GT(actuator.counters.at("contested_stop_slots"), 100);
  EXPECT_GE(test::rowsIn(run.dir + "/trajectory.csv"), 400);
}

}  // namespace
}  // namespace ugv
