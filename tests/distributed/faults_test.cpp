// Start-up and mid-run faults of a distributed lock-step run: a missing peer
// (exit 3), a killed peer (exit 4 within 5 s), a stopped peer (exit 128+n),
// and the files every process leaves: whole rows only, mergeable. Stalls
// (SIGSTOP): longer than run.peer_timeout_s, the peers name the stalled
// process and it names itself, blaming nobody; shorter, the run goes on.
#include <gtest/gtest.h>

#include <signal.h>

#include <fstream>

#include "node/csv_part.hpp"
#include "node/node_stats.hpp"
#include "node/run_parts.hpp"
#include "tests/distributed/harness.hpp"

namespace ugv {
namespace {

using namespace std::chrono_literals;
using test::Children;

/// Every part in `dir` ends with a whole line and parses; all have `slots`
/// rows or one more (a process may finish a slot its peers never saw).
void expectWholeParts(const std::string& dir) {
  bool truncated = false;
  const std::size_t slots = readPart<SensorPart>(dir, &truncated).size();
  EXPECT_FALSE(truncated);
  const auto expectRows = [&](std::size_t rows, const char* file) {
    EXPECT_FALSE(truncated) << file;
    EXPECT_GE(rows + 1, slots) << file;
    EXPECT_LE(rows, slots + 1) << file;
  };
  expectRows(readPart<ControllerPart>(dir, &truncated).size(), ControllerPart::kFile);
  expectRows(readPart<S2cPart>(dir, &truncated).size(), S2cPart::kFile);
  expectRows(readPart<C2aPart>(dir, &truncated).size(), C2aPart::kFile);
  expectRows(readPart<ActuatorPart>(dir, &truncated).size(), ActuatorPart::kFile);
  EXPECT_GT(slots, 0u);
}

TEST(Faults, StartupTimeoutNamesTheMissingPeer) {
  const std::string dir = test::freshDir("startup_timeout");
  const std::vector<std::string> started = {"sensor", "channel", "actuator"};
  Children children;
  test::startRoles(children, started, "circle", {"run.startup_timeout_s=2"}, test::claimDomain(), dir);
  for (const std::string& role : started) {
    EXPECT_EQ(children.wait(role, 10s), 3) << role;
    const std::string log = test::readText(dir + "/" + role + ".log");
    EXPECT_NE(log.find("start-up timeout"), std::string::npos) << log;
    EXPECT_NE(log.find("controller (no status heard)"), std::string::npos) << log;
    EXPECT_EQ(readNodeStats(dir + "/" + role + ".stats.yaml").exit_code, 3);
  }
}

/// Starts a long circle run, waits until it is well under way, applies
/// `signal_number` to `victim` and checks that the others exit 4 within 5 s
/// naming it, with whole, mergeable parts. Returns the victim's status.
std::optional<int> stopMidRun(const std::string& victim, int signal_number, const std::string& dir) {
  Children children;
  test::startRoles(children, test::kRoles, "circle", {}, test::claimDomain(), dir);
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (test::rowsIn(dir + "/actuator.csv") < 200 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_GE(test::rowsIn(dir + "/actuator.csv"), 200) << "the run did not get going";
  children.signal(victim, signal_number);
  const auto stopped_at = std::chrono::steady_clock::now();
  const std::optional<int> victim_status = children.wait(victim, 10s);
  for (const std::string& role : test::kRoles) {
    if (role == victim) continue;
    EXPECT_EQ(children.wait(role, 6s), 4) << role;
    EXPECT_LT(std::chrono::steady_clock::now() - stopped_at, 5s + 500ms) << role << " noticed too late";
    const std::string log = test::readText(dir + "/" + role + ".log");
    EXPECT_NE(log.find("lost peer " + victim), std::string::npos) << log;
  }
  expectWholeParts(dir);
  std::vector<std::string> merge = test::scenarioArgs("circle", {});
  merge.insert(merge.end(), {"--run", dir});
  EXPECT_EQ(test::runToEnd(test::binary("ugv_merge"), merge, dir + "/merge.log"), 0) << test::readText(dir + "/merge.log");
  EXPECT_NE(test::readText(dir + "/metrics.yaml").find("complete: false"), std::string::npos);
  return victim_status;
}

TEST(Faults, KilledControllerEndsTheOthersWithExit4AndWholeFiles) {
  EXPECT_EQ(stopMidRun("controller", SIGKILL, test::freshDir("killed_controller")), 128 + SIGKILL);
}

TEST(Faults, SigtermEndsAProcessCleanly) {
  const std::string dir = test::freshDir("sigterm_actuator");
  EXPECT_EQ(stopMidRun("actuator", SIGTERM, dir), 128 + SIGTERM);
  const NodeStats stats = readNodeStats(dir + "/actuator.stats.yaml");
  EXPECT_EQ(stats.exit_code, 128 + SIGTERM);
  EXPECT_EQ(stats.slots, test::rowsIn(dir + "/actuator.csv"));
}

/// Waits until `dir`/actuator.csv has `rows` rows (at most 30 s).
void awaitRows(const std::string& dir, long rows) {
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (test::rowsIn(dir + "/actuator.csv") < rows && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_GE(test::rowsIn(dir + "/actuator.csv"), rows) << "the run did not get going";
}

TEST(Faults, TheMergeRefusesAFolderWithoutPartsAndConflictingIncarnations) {
  const std::string dir = test::freshDir("merge_codes");
  std::vector<std::string> merge = test::scenarioArgs("circle", {"duration_s=1"});
  merge.insert(merge.end(), {"--run", dir});
  EXPECT_EQ(test::runToEnd(test::binary("ugv_merge"), merge, dir + "/merge.log"), 10);
  EXPECT_NE(test::readText(dir + "/merge.log").find("sensor.csv is missing"), std::string::npos);
  Children children;
  test::startRoles(children, test::kRoles, "circle", {"duration_s=1"}, test::claimDomain(), dir);
  for (const std::string& role : test::kRoles) ASSERT_EQ(children.wait(role, 30s), 0) << role;
  EXPECT_EQ(test::runToEnd(test::binary("ugv_merge"), merge, dir + "/merge.log"), 0);
  // A second incarnation's actuator part that disagrees at slot 0.
  std::string text = test::readText(dir + "/actuator.csv");
  const std::size_t row = text.find('\n') + 1;
  text.replace(row, text.find(',', row) - row + 1, "0,");  // keep the slot
  text.insert(text.find(',', row) + 1, "9");                // v = 9...
  std::ofstream(dir + "/actuator.2.csv") << text;
  EXPECT_EQ(test::runToEnd(test::binary("ugv_merge"), merge, dir + "/merge.log"), 11);
  EXPECT_NE(test::readText(dir + "/merge.log").find("actuator.2.csv: slot 0 differs"), std::string::npos)
      << test::readText(dir + "/merge.log");
}

class LongStall : public ::testing::TestWithParam<std::string> {};

TEST_P(LongStall, TheStalledProcessNamesItselfAndThePeersNameIt) {
  const std::string victim = GetParam();
  const std::string dir = test::freshDir("long_stall_" + victim);
  // Without the MPC's path guide: with it, the resumed controller aborted
  // inside Fast DDS 2.9.1 (PDP::check_remote_participant_liveliness asserts
  // on a released participant proxy) in 5 of 30 runs, exit 134 instead of 4;
  // without it in none of 26 (docs/design.md, Known gaps).
  const std::vector<std::string> sets = {"run.peer_timeout_s=1", "controller.mpc.path.enabled=false"};
  Children children;
  test::startRoles(children, test::kRoles, "circle", sets, test::claimDomain(), dir);
  awaitRows(dir, 200);
  children.signal(victim, SIGSTOP);
  std::this_thread::sleep_for(2500ms);  // 2.5 x the timeout
  children.signal(victim, SIGCONT);
  for (const std::string& role : test::kRoles) {
    EXPECT_EQ(children.wait(role, 10s), 4) << role;
    const std::string log = test::readText(dir + "/" + role + ".log");
    if (role == victim) {
      EXPECT_NE(log.find("this process stalled for"), std::string::npos) << log;
      EXPECT_EQ(log.find("lost peer"), std::string::npos) << "the stalled process blamed a peer:\n" << log;
      EXPECT_NE(readNodeStats(dir + "/" + role + ".stats.yaml").outcome.find("stalled"), std::string::npos);
    } else {
      EXPECT_NE(log.find("lost peer " + victim), std::string::npos) << log;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Faults, LongStall, ::testing::Values("channel", "controller", "actuator"));

TEST(Faults, AStallShorterThanTheTimeoutDoesNotEndTheRun) {
  const std::string dir = test::freshDir("short_stall");
  // 4 s: the stall (1.5 s from slot 200) and 0.5 s of run after it, enough
  // to show the run goes on and ends equal to ugv_sim; run.peer_timeout_s
  // is 2.5 by default.
  const std::vector<std::string> sets = {"duration_s=4"};
  Children children;
  test::startRoles(children, test::kRoles, "circle", sets, test::claimDomain(), dir);
  awaitRows(dir, 200);
  children.signal("controller", SIGSTOP);
  std::this_thread::sleep_for(1500ms);
  children.signal("controller", SIGCONT);
  for (const std::string& role : test::kRoles) {
    EXPECT_EQ(children.wait(role, 60s), 0) << role << ":\n" << test::readText(dir + "/" + role + ".log");
  }
  EXPECT_NE(test::readText(dir + "/controller.log").find("within run.peer_timeout_s, going on"), std::string::npos);
  std::vector<std::string> merge = test::scenarioArgs("circle", sets);
  merge.insert(merge.end(), {"--run", dir});
  ASSERT_EQ(test::runToEnd(test::binary("ugv_merge"), merge, dir + "/merge.log"), 0) << test::readText(dir + "/merge.log");
  std::vector<std::string> sim = test::scenarioArgs("circle", sets);
  sim.insert(sim.end(), {"--out", dir + "/sim"});
  ASSERT_EQ(test::runToEnd(test::binary("ugv_sim"), sim, dir + "/sim.log"), 0);
  EXPECT_EQ(test::readText(dir + "/trajectory.csv"), test::readText(dir + "/sim/trajectory.csv"));
}

}  // namespace
}  // namespace ugv
