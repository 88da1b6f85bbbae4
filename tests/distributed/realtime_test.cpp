// Real-time distributed runs (run.mode realtime): a short circle finishes
// and merges with the realtime: figures, and a controller killed mid-run and
// restarted is re-bound: the actuator exhausts its buffer (safe stop) about
// 1 s into the outage and applies inputs again once the new controller is
// in. The channel, the controller and the actuator can each be killed and
// restarted: the merge reports the gap and the restart; a restarted
// controller holds the vehicle until its estimate is trusted, with an
// obstacle near. Wall-clock figures are only bounded loosely (the tests share 2 cores
// with each other); the measured ones are in docs/distributed.md.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <functional>

#include "node/csv_part.hpp"
#include "controller/estimation/rejoin_prior.hpp"
#include "tests/distributed/harness.hpp"

namespace ugv {
namespace {

using namespace std::chrono_literals;
using test::Children;

/// Starts the roles, waits for each (all must exit 0) and merges the run.
void finishAndMerge(Children& children, const std::vector<std::string>& roles, const std::vector<std::string>& sets,
                    const std::string& dir) {
  for (const std::string& role : roles) {
    EXPECT_EQ(children.wait(role, 30s), 0) << role << ":\n" << test::readText(dir + "/" + role + ".log");
  }
  std::vector<std::string> args = test::scenarioArgs("circle", sets);
  args.insert(args.end(), {"--run", dir});
  ASSERT_EQ(test::runToEnd(test::binary("ugv_merge"), args, dir + "/merge.log"), 0)
      << test::readText(dir + "/merge.log");
}

/// Waits until `dir`/`part` (default actuator.csv) has `rows` rows (at most 30 s).
void awaitRows(const std::string& dir, long rows, const std::string& part = "actuator.csv") {
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (test::rowsIn(dir + "/" + part) < rows && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_GE(test::rowsIn(dir + "/" + part), rows) << part;
}

/// The values of `column` in `dir`/trajectory.csv, as numbers.
std::vector<double> column(const std::string& dir, const std::string& name) {
  const CsvTable table = readCsv(dir + "/trajectory.csv");
  const auto it = std::find(table.columns.begin(), table.columns.end(), name);
  EXPECT_NE(it, table.columns.end()) << name;
  const auto index = static_cast<std::size_t>(it - table.columns.begin());
  std::vector<double> values;
  for (const std::vector<std::string>& row : table.rows) values.push_back(std::stod(row.at(index)));
  return values;
}

TEST(Realtime, ShortCircleFinishesAndMerges) {
  const std::string dir = test::freshDir("realtime_circle");
  const std::vector<std::string> sets = {"run.mode=realtime", "duration_s=3"};
  Children children;
  test::startRoles(children, test::kRoles, "circle", sets, test::claimDomain(), dir);
  finishAndMerge(children, test::kRoles, sets, dir);
  const YAML::Node metrics = YAML::LoadFile(dir + "/metrics.yaml");
  EXPECT_TRUE(metrics["dds"]["complete"].as<bool>());
  EXPECT_EQ(metrics["safety"]["collisions"].as<long>(), 0);
  const YAML::Node realtime = metrics["realtime"];
  ASSERT_TRUE(realtime) << "no realtime: section";
  // The plant's misses are slots whose applied input came after the slot's
  // end. Idle, it is 0; the bound only catches a broken schedule, allowing
  // for the other tests competing for the 2 cores.
  EXPECT_LT(realtime["deadline_miss_fraction"]["sensor"].as<double>(), 0.2);
  // Each process's missed slots, as many as it counted, and the epoch they
  // are laid out from (the one every process logged at start).
  for (const std::string& role : test::kRoles) {
    EXPECT_EQ(realtime["missed_slots"][role].as<std::vector<long>>().size(),
              realtime["deadline_misses"][role].as<std::size_t>()) << role;
  }
  const std::string sensor_log = test::readText(dir + "/sensor.log");
  EXPECT_NE(sensor_log.find("from epoch " + std::to_string(realtime["epoch_ns"].as<std::int64_t>()) + " ns"),
            std::string::npos);
  for (const char* hop : {"sensor_to_channel", "channel_to_controller", "controller_to_channel",
                          "channel_to_actuator", "actuator_to_plant"}) {
    EXPECT_GT(realtime["hop_latency_ms"][hop]["samples"].as<long>(), 250) << hop;
  }
}

TEST(Realtime, RestartedControllerTakesOverAfterTheOutage) {
  const std::string dir = test::freshDir("realtime_restart");
  const std::vector<std::string> sets = {"run.mode=realtime", "duration_s=6"};
  const int domain = test::claimDomain();
  const std::vector<std::string> others = {"sensor", "channel", "actuator"};
  Children children;
  test::startRoles(children, test::kRoles, "circle", sets, domain, dir);
  awaitRows(dir, 150);
  children.signal("controller", SIGKILL);
  const long killed_at = test::rowsIn(dir + "/actuator.csv");
  EXPECT_EQ(children.wait("controller", 5s), 128 + SIGKILL);
  awaitRows(dir, 300);
  const long restarted_at = test::rowsIn(dir + "/actuator.csv");
  std::vector<std::string> args = test::scenarioArgs("circle", sets);
  args.insert(args.end(), {"--domain", std::to_string(domain), "--out", dir});
  children.launch("controller", test::binary("ugv_controller"), args, dir + "/controller2.log");
  finishAndMerge(children, test::kRoles, sets, dir);

  const std::vector<double> exhausted = column(dir, "buffer_exhausted");
  const std::vector<double> v = column(dir, "v");
  ASSERT_EQ(exhausted.size(), 600u);
  // The buffer (100 slots) carries the actuator through the first second.
  const auto first_exhausted = std::find(exhausted.begin() + killed_at, exhausted.end(), 1.0) - exhausted.begin();
  EXPECT_GE(first_exhausted, killed_at + 80);
  EXPECT_LE(first_exhausted, killed_at + 110);
  // Control resumes once the new controller is bound (the old one silent
  // for 2.5 s), well before the end.
  long resumed = -1;
  for (std::size_t k = static_cast<std::size_t>(restarted_at); k < v.size(); ++k) {
    if (exhausted[k] == 0.0 && v[k] != 0.0) {
      resumed = static_cast<long>(k);
      break;
    }
  }
  EXPECT_GT(resumed, 0) << "no input applied after the restart";
  EXPECT_LT(resumed, 550);
  const YAML::Node metrics = YAML::LoadFile(dir + "/metrics.yaml");
  EXPECT_GT(metrics["realtime"]["controller_absent_slots"].as<long>(), 100);
  EXPECT_GT(metrics["actuator"]["safe_stop_slots"].as<long>(), 50);
  // The run went without its controller for a while: degraded, and it says so.
  EXPECT_TRUE(metrics["realtime"]["degraded"].as<bool>());
  EXPECT_NE(metrics["realtime"]["degraded_reason"].as<std::string>().find("controller has no rows for"),
            std::string::npos);
}

/// Kills `victim` of a real-time circle run of `sets` once the plant has
/// `kill_at` rows and starts it again (same command) at `restart_at`; every
/// process must finish and the merge succeed. The merged metrics.
/// `while_down` runs between the kill and the restart.
YAML::Node killAndRestart(const std::string& victim, long kill_at, long restart_at,
                          const std::vector<std::string>& sets, const std::string& dir,
                          const std::function<void()>& while_down = [] {}) {
  const int domain = test::claimDomain();
  Children children;
  test::startRoles(children, test::kRoles, "circle", sets, domain, dir);
  awaitRows(dir, kill_at, "sensor.csv");  // the plant's part: it is never the one killed
  children.signal(victim, SIGKILL);
  EXPECT_EQ(children.wait(victim, 5s), 128 + SIGKILL);
  while_down();
  awaitRows(dir, restart_at, "sensor.csv");
  std::vector<std::string> args = test::scenarioArgs("circle", sets);
  args.insert(args.end(), {"--domain", std::to_string(domain), "--out", dir});
  children.launch(victim, test::binary("ugv_" + victim), args, dir + "/" + victim + "2.log");
  finishAndMerge(children, test::kRoles, sets, dir);
  return YAML::LoadFile(dir + "/metrics.yaml");
}

class RealtimeRestart : public ::testing::TestWithParam<std::string> {};

TEST_P(RealtimeRestart, ARestartedProcessTakesOverAndItsGapIsReported) {
  const std::string victim = GetParam();
  const std::string part = victim == "channel" ? "channel_c2a" : victim;
  const std::string dir = test::freshDir("realtime_restart_" + victim);
  const YAML::Node metrics = killAndRestart(victim, 150, 280, {"run.mode=realtime", "duration_s=5",
                                                              "run.peer_timeout_s=1"}, dir);
  // Its rows stop at the kill and start again after the restart: one gap,
  // one restart, and rows to the end of the run.
  const YAML::Node gaps = metrics["dds"]["gaps"][part];
  ASSERT_EQ(gaps.size(), 1u) << gaps;
  EXPECT_GE(gaps[0][0].as<long>(), 140);
  EXPECT_LE(gaps[0][1].as<long>(), 450);
  ASSERT_EQ(metrics["dds"]["restarts"][part].size(), 1u);
  EXPECT_EQ(metrics["dds"]["restarts"][part][0].as<long>(), gaps[0][1].as<long>() + 1);
  EXPECT_EQ(metrics["dds"]["slots_merged"].as<long>(), 500);
  EXPECT_EQ(metrics["dds"]["processes"][victim + ".2"]["exit_code"].as<int>(), 0);
  EXPECT_EQ(metrics["dds"]["processes"][victim]["exit_code"].as<int>(), -1) << "the killed one left no report";
  // The run went without it for those slots: degraded, naming the part and its gap.
  EXPECT_TRUE(metrics["realtime"]["degraded"].as<bool>());
  const std::string named = fmt::format("{} has no rows for {} slots ({}..{})", part,
                                        gaps[0][1].as<long>() - gaps[0][0].as<long>() + 1, gaps[0][0].as<long>(),
                                        gaps[0][1].as<long>());
  EXPECT_NE(metrics["realtime"]["degraded_reason"].as<std::string>().find(named), std::string::npos)
      << metrics["realtime"]["degraded_reason"];
}

INSTANTIATE_TEST_SUITE_P(Realtime, RealtimeRestart, ::testing::Values("channel", "controller", "actuator"));

TEST(Realtime, ARestartedControllerHoldsTheVehicleUntilItsEstimateIsTrusted) {
  // Killed at 3 s, as moving obstacle 4 closes in (clearance 0.7 m at slot
  // 300, 0.2 m at 450 in ugv_sim), restarted at 4.3 s (netns.realtime_restart_*
  // restart it 0.3 s and 2 s after the kill).
  const std::string dir = test::freshDir("realtime_hold");
  const YAML::Node metrics = killAndRestart("controller", 300, 430, {"run.mode=realtime", "duration_s=8",
                                                                    "run.peer_timeout_s=1"}, dir);
  EXPECT_EQ(metrics["safety"]["collisions"].as<long>(), 0);
  EXPECT_GE(metrics["safety"]["min_clearance_m"].as<double>(), 0.10);
  // Held slots: the first incarnation's few before its first reading, then
  // the restarted one's until it trusts its estimate.
  const long held = metrics["realtime"]["controller_held_slots"].as<long>();
  const CsvTable table = readCsv(dir + "/trajectory.csv");
  const auto status = std::find(table.columns.begin(), table.columns.end(), "controller_status_name") -
                      table.columns.begin();
  long held_before_kill = 0, last_held = -1;
  for (std::size_t k = 0; k < table.rows.size(); ++k) {
    if (table.rows[k][static_cast<std::size_t>(status)] != "held") continue;
    last_held = static_cast<long>(k);
    held_before_kill += k < 300;
  }
  EXPECT_LE(held_before_kill, 10) << "only the slots before the first reading";
  const long held_after_restart = held - held_before_kill;
  // It started from its predecessor's plan checkpoint, so it held at least
  // informed_min_fused_readings (5) slots, not min_fused_readings (20).
  EXPECT_EQ(metrics["dds"]["processes"]["controller.2"]["counters"]["rejoined_from_plan"].as<long>(), 1);
  EXPECT_GE(held_after_restart, 5) << "at least informed_min_fused_readings slots";
  EXPECT_LT(held_after_restart, 200);
  EXPECT_EQ(metrics["dds"]["processes"]["controller.2"]["counters"]["held_slots"].as<long>(), held_after_restart);
  // Then it steers again: inputs other than stops after the held slots.
  const std::vector<double> v = column(dir, "v");
  long moving_after = 0;
  ASSERT_GT(last_held, 300);
  for (std::size_t k = static_cast<std::size_t>(last_held) + 1; k < v.size(); ++k) moving_after += v[k] != 0.0;
  EXPECT_GT(moving_after, 100) << "control did not resume";
}

TEST(Realtime, ARestartedControllerWhoseCheckpointLiesStartsAgainFromTheBeacon) {
  // As above, but while the controller is down its checkpoint is moved 1.5 m
  // off where the vehicle went, as sure of itself as before: the first
  // readings contradict it, the prior is discarded for the uninformative
  // one, which then holds for its 20 readings, and the run goes on safely.
  const std::string dir = test::freshDir("realtime_lying_checkpoint");
  const std::string path = dir + "/controller.plan_checkpoint";
  const YAML::Node metrics = killAndRestart(
      "controller", 300, 430, {"run.mode=realtime", "duration_s=8", "run.peer_timeout_s=1"}, dir, [&] {
        std::optional<PlanCheckpoint> checkpoint = parsePlanCheckpoint(test::readText(path));
        ASSERT_TRUE(checkpoint) << "no checkpoint of the killed controller";
        checkpoint->estimate.x += 1.5;
        std::ofstream(path) << formatPlanCheckpoint(*checkpoint);
      });
  const YAML::Node counters = metrics["dds"]["processes"]["controller.2"]["counters"];
  EXPECT_EQ(counters["rejoined_from_plan"].as<long>(), 1);
  EXPECT_EQ(counters["rejoin_prior_discarded"].as<long>(), 1);
  EXPECT_GE(counters["held_slots"].as<long>(), 20) << "at least min_fused_readings slots";
  EXPECT_EQ(metrics["safety"]["collisions"].as<long>(), 0);
  EXPECT_GE(metrics["safety"]["min_clearance_m"].as<double>(), 0.10);
  EXPECT_EQ(metrics["dds"]["processes"]["controller.2"]["exit_code"].as<int>(), 0);
  const std::vector<double> v = column(dir, "v");
  EXPECT_GT(std::count_if(v.begin() + 500, v.end(), [](double x) { return x != 0.0; }), 100)
      << "control did not resume";
}

}  // namespace
}  // namespace ugv
