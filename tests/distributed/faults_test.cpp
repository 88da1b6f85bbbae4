// Start-up and mid-run faults of a distributed lock-step run: a missing peer
// (exit 3), a killed peer (exit 4 within 5 s), a stopped peer (exit 128+n),
// and the files every process leaves: whole rows only, mergeable.
#include <gtest/gtest.h>

#include <signal.h>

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

}  // namespace
}  // namespace ugv
