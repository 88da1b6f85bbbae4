// A foreign-vendor attacker (ugv_cyclone_attacker: Eclipse Cyclone DDS, its
// types generated from the same IDL, in the run's domain from before the run
// starts, knowing its run id):
//  - against a default lock-step run it reads every topic, replays what it
//    reads, writes hostile samples on every topic and floods the control
//    packets: the run must still equal ugv_sim, and the processes must have
//    counted what they refused;
//  - claiming the controller before the launcher's own controller exists (or
//    the actuator mid-run) must end the run with exit 5, role_contested;
//  - against a --secure run it must discover no endpoint and receive no
//    sample, and the run must still equal ugv_sim.
// (The same attacks from a Fast DDS participant: rogue_test.cpp,
// contest_test.cpp, security_test.cpp.)
#include <gtest/gtest.h>
#include <signal.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>

#include "node/node_options.hpp"
#include "node/node_stats.hpp"
#include "node/peers.hpp"
#include "tests/distributed/harness.hpp"
#include "tests/distributed/run_checks.hpp"

namespace ugv {
namespace {

using namespace std::chrono_literals;
using test::Children;

std::uint64_t runIdOf(const std::vector<std::string>& sets) {
  const ScenarioArgs args{{test::scenario("circle")}, sets, std::nullopt};
  return scenarioRunId(loadScenario(args));
}

/// The data topics of a run (common/dds/topics.hpp).
const std::vector<std::string> kDataTopics = {"ugv/sensor_packets", "ugv/sensor_frames", "ugv/control_packets",
                                              "ugv/control_frames", "ugv/applied_inputs"};

/// ugv_cyclone_attacker in `domain` against the circle run with `sets`;
/// `flags` say what it does. Its log and report are in `dir`.
class Attacker {
 public:
  Attacker(int domain, const std::vector<std::string>& sets, const std::vector<std::string>& flags,
           const std::string& dir)
      : report_(dir + "/attacker.yaml"), log_(dir + "/attacker.log") {
    std::vector<std::string> args{"--domain", std::to_string(domain), "--run-id", std::to_string(runIdOf(sets)),
                                  "--report", report_, "--seconds", "120"};
    args.insert(args.end(), flags.begin(), flags.end());
    child_.launch("attacker", test::binary("ugv_cyclone_attacker"), args, log_);
    // Give it the time to announce itself: it is there before the run.
    std::this_thread::sleep_for(1s);
  }

  /// Stops it (SIGTERM) and reads its report.
  YAML::Node stop() {
    child_.signal("attacker", SIGTERM);
    EXPECT_EQ(child_.wait("attacker", 10s), 0) << test::readText(log_);
    return YAML::LoadFile(report_);
  }

  const std::string& log() const { return log_; }

 private:
  std::string report_;
  std::string log_;
  Children child_;
};

/// Waits for the four roles of a run in `dir`, merges it and compares it with
/// ugv_sim's.
void expectEqualsSim(Children& roles, const std::vector<std::string>& sets, const std::string& dir) {
  const std::string expected = test::simTrajectory("circle", sets, dir);
  ASSERT_TRUE(test::finishAndMerge(roles, "circle", sets, dir));
  EXPECT_TRUE(test::readText(dir + "/trajectory.csv") == expected) << "the attacker changed the run";
}

TEST(CycloneAttacker, HostileSamplesChangeNothingAndAreCounted) {
  const std::string dir = test::freshDir("cyclone_hostile");
  // 1000 slots: Fast DDS may take the attacker's readers in a few hundred
  // slots late (its discovery repairs lost announcements by heartbeat), and
  // every topic must still have reached it.
  const std::vector<std::string> sets = {"duration_s=10"};
  const int domain = test::claimDomain();
  Attacker attacker(domain, sets, {"--hostile"}, dir);
  Children roles;
  test::startRoles(roles, test::kRoles, "circle", sets, domain, dir);
  expectEqualsSim(roles, sets, dir);
  const YAML::Node report = attacker.stop();

  // It read the run: every data topic, every status topic but none of its own.
  EXPECT_GT(report["matched_writers"].as<long>(), 0) << test::readText(attacker.log());
  EXPECT_GT(report["endpoints_seen"].as<long>(), 0);
  for (const std::string& topic : kDataTopics) EXPECT_GT(report["samples"][topic].as<long>(), 0) << topic;
  for (const std::string& identity : roleIdentities()) {
    EXPECT_GT(report["samples"][statusTopic(identity)].as<long>(), 0) << identity;
  }
  // Fast DDS's readers took its writes: each process refused some.
  EXPECT_GT(report["matched_readers"].as<long>(), 0);
  EXPECT_GT(report["written"].as<long>(), 10000) << "the flood did not get out";
  std::map<std::string, long> by_reason;
  for (const std::string& role : test::kRoles) {
    const NodeStats stats = readNodeStats(dir + "/" + role + ".stats.yaml");
    EXPECT_GT(totalRejected(stats), 0) << role;
    EXPECT_FALSE(stats.role_contested) << role;
    for (const auto& [topic, reasons] : stats.rejected) {
      for (const auto& [reason, count] : reasons) by_reason[reason] += count;
    }
  }
  EXPECT_GT(by_reason["foreign_sender"], 0);
  EXPECT_GT(by_reason["not_permitted"], 0);
  const std::string metrics = test::readText(dir + "/metrics.yaml");
  EXPECT_NE(metrics.find("role_contested: false"), std::string::npos) << metrics;
}

/// deploy/run_scenario.sh on circle with `sets` while the attacker runs with
/// `flags`; its exit status, and metrics.yaml in `metrics`.
int launchAgainst(const std::string& name, const std::vector<std::string>& sets,
                  const std::vector<std::string>& flags, std::string& metrics, std::string& dir) {
  ::setenv("UGV_BUILD_DIR", UGV_BINARY_DIR, 1);
  dir = test::freshDir(name);
  const int domain = test::claimDomain();
  Attacker attacker(domain, sets, flags, dir);
  std::vector<std::string> command{std::string(UGV_SOURCE_DIR) + "/deploy/run_scenario.sh", test::scenario("circle"),
                                   "--domain", std::to_string(domain), "--out", dir + "/run"};
  for (const std::string& s : sets) command.insert(command.end(), {"--set", s});
  Children launcher;
  launcher.launch("run_scenario", "/bin/bash", command, dir + "/run_scenario.log");
  const int exit_code = launcher.wait("run_scenario", 90s).value_or(-1);
  EXPECT_GT(attacker.stop()["claims"].as<long>(), 0);
  metrics = test::readText(dir + "/run/metrics.yaml");
  return exit_code;
}

TEST(CycloneAttacker, AControllerClaimBeforeTheRunEndsItWithExitFive) {
  std::string metrics, dir;
  const int exit_code = launchAgainst("cyclone_claim_early", {"duration_s=5"}, {"--claim", "controller"}, metrics, dir);
  EXPECT_EQ(exit_code, 5) << test::readText(dir + "/run_scenario.log");
  EXPECT_NE(metrics.find("role_contested: true"), std::string::npos) << metrics;
  const NodeStats controller = readNodeStats(dir + "/run/controller.stats.yaml");
  EXPECT_EQ(controller.exit_code, 5) << controller.outcome;
  EXPECT_LT(readNodeStats(dir + "/run/actuator.stats.yaml").slots, 500) << "the run went on";
}

TEST(CycloneAttacker, AnActuatorClaimDuringTheRunEndsItWithExitFive) {
  std::string metrics, dir;
  const int exit_code =
      launchAgainst("cyclone_claim_mid_run", {"duration_s=30", "controller.algorithm=pid"},
                    {"--claim", "actuator", "--claim-when-running"}, metrics, dir);
  EXPECT_EQ(exit_code, 5) << test::readText(dir + "/run_scenario.log");
  EXPECT_NE(metrics.find("role_contested: true"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("complete: false"), std::string::npos) << metrics;
}

TEST(CycloneAttacker, SeesNothingOfASecureRun) {
  const std::string dir = test::freshDir("cyclone_secure");
  const std::string pki = dir + "/pki";
  test::makePki(pki);
  const std::vector<std::string> sets = {"duration_s=5"};
  const int domain = test::claimDomain();
  // Blind: it never sees the run start, so it attacks from its own start.
  Attacker attacker(domain, sets, {"--hostile", "--blind", "--claim", "controller"}, dir);
  Children roles;
  test::startRoles(roles, test::kRoles, "circle", sets, domain, dir, {"--secure", pki});
  expectEqualsSim(roles, sets, dir);
  const YAML::Node report = attacker.stop();

  EXPECT_EQ(report["endpoints_seen"].as<long>(), 0) << test::readText(attacker.log());
  EXPECT_EQ(report["matched_writers"].as<long>(), 0);
  EXPECT_EQ(report["matched_readers"].as<long>(), 0);
  for (const auto& topic : report["samples"]) EXPECT_EQ(topic.second.as<long>(), 0) << topic.first;
  EXPECT_GT(report["claims"].as<long>(), 0) << "it did not try";
  EXPECT_GT(report["written"].as<long>(), 10000) << "it did not try";
  const std::string metrics = test::readText(dir + "/metrics.yaml");
  EXPECT_NE(metrics.find("secure: true"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("role_contested: false"), std::string::npos) << metrics;
  // Which processes meet the attacker's announcements before the run ends
  // depends on the discovery timing (the attacker announces itself rarely and
  // a loaded host may start a role late), so the refusal must be counted by
  // at least one of them, not by each.
  long refused = 0;
  for (const std::string& role : test::kRoles) {
    const NodeStats stats = readNodeStats(dir + "/" + role + ".stats.yaml");
    EXPECT_EQ(totalRejected(stats), 0) << role << ": nothing got through";
    refused += stats.counters.at("failed_authentications");
  }
  EXPECT_GE(refused, 1) << "no process counted the attacker it refused";
}

}  // namespace
}  // namespace ugv
