// Incarnations and part histories: a restarted process gets files of its
// own, never overwrites an earlier one's, refuses a folder of another run,
// and the merge side joins incarnations by slot, finds gaps and conflicts.
// The stall detector's arithmetic.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "node/csv_part.hpp"
#include "node/incarnation.hpp"
#include "node/node_stats.hpp"
#include "node/part_history.hpp"
#include "node/run_parts.hpp"
#include "node/stall_detector.hpp"
#include "scenario/config_error.hpp"
#include "tests/distributed/harness.hpp"

namespace ugv {
namespace {

using namespace std::chrono_literals;

TEST(Incarnation, FilesOfLaterIncarnationsCarryTheirNumber) {
  EXPECT_EQ(incarnationFile("actuator.csv", 1), "actuator.csv");
  EXPECT_EQ(incarnationFile("actuator.csv", 2), "actuator.2.csv");
  EXPECT_EQ(incarnationFile("channel_s2c.csv", 12), "channel_s2c.12.csv");
  EXPECT_EQ(incarnationFile("controller.stats.yaml", 3), "controller.3.stats.yaml");
}

TEST(Incarnation, EachClaimGetsTheNextNumberAndOtherRunsAreRefused) {
  const std::string dir = test::freshDir("incarnation_claim");
  EXPECT_EQ(claimIncarnation(dir, "controller", "00000000000000aa"), 1);
  NodeStats first;
  first.role = "controller";
  first.run_id = "00000000000000aa";
  writeNodeStats(dir, first);
  EXPECT_EQ(claimIncarnation(dir, "controller", "00000000000000aa"), 2);
  EXPECT_EQ(claimIncarnation(dir, "actuator", "00000000000000aa"), 1);
  EXPECT_TRUE(std::filesystem::exists(dir + "/controller.2.stats.yaml"));
  EXPECT_THROW(claimIncarnation(dir, "controller", "00000000000000bb"), ConfigError);
  const std::vector<IncarnationFile> found = incarnationsOf(dir, "controller.stats.yaml");
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].incarnation, 1);
  EXPECT_EQ(found[1].incarnation, 2);
}

// The real-time stats keep the epoch to the nanosecond (a double would round
// 1.8e18 ns to 256 ns) and the missed slots in order.
TEST(NodeStats, RealTimeStatsKeepTheEpochAndTheMissedSlots) {
  const std::string dir = test::freshDir("node_stats_realtime");
  NodeStats written;
  written.role = "channel";
  written.run_id = "00000000000000aa";
  written.figures = {{"deadline_misses", 3.0}, {"deadline_miss_fraction", 0.0006}};
  written.epoch_ns = 1798183200558411967;
  written.missed_slots = {351, 352, 4836};
  writeNodeStats(dir, written);
  const NodeStats read = readNodeStats(dir + "/channel.stats.yaml");
  EXPECT_EQ(read.epoch_ns, 1798183200558411967);
  EXPECT_EQ(read.missed_slots, (std::vector<Slot>{351, 352, 4836}));
  EXPECT_EQ(read.figures, written.figures);
}

TEST(NodeStats, LockStepStatsHaveNoRealTimeFields) {
  const std::string dir = test::freshDir("node_stats_lockstep");
  NodeStats written;
  written.role = "sensor";
  written.run_id = "00000000000000aa";
  writeNodeStats(dir, written);
  EXPECT_EQ(test::readText(dir + "/sensor.stats.yaml").find("epoch_ns"), std::string::npos);
  const NodeStats read = readNodeStats(dir + "/sensor.stats.yaml");
  EXPECT_EQ(read.epoch_ns, 0);
  EXPECT_TRUE(read.missed_slots.empty());
}

TEST(CsvWriter, NeverOverwritesAnExistingFile) {
  const std::string path = test::freshDir("csv_exclusive") + "/part.csv";
  {
    CsvWriter first(path, {"a", "b"});
    first.writeRow({"1", "2"});
  }
  EXPECT_THROW(CsvWriter(path, {"a", "b"}), std::runtime_error);
  EXPECT_EQ(test::readText(path), "a,b\n1,2\n");
}

ActuatorPart actuatorRow(Slot k, double v) {
  ActuatorPart row;
  row.slot = k;
  row.applied = Input{v, 0.0};
  return row;
}

TEST(PartHistory, JoinsIncarnationsBySlotAndReportsGapsAndStarts) {
  const std::string dir = test::freshDir("part_history");
  {
    PartWriter<ActuatorPart> first(dir, 1);
    for (Slot k = 0; k < 5; ++k) first.write(actuatorRow(k, 0.1 * static_cast<double>(k)));
  }
  { std::ofstream(dir + "/actuator.csv", std::ios::app) << "5,0."; }  // the row cut by the kill
  {
    PartWriter<ActuatorPart> second(dir, 2);
    for (Slot k = 8; k < 10; ++k) second.write(actuatorRow(k, 1.0));
  }
  const PartHistory<ActuatorPart> history = readPartHistory<ActuatorPart>(dir);
  EXPECT_TRUE(history.found);
  EXPECT_TRUE(history.truncated);
  EXPECT_EQ(history.rows.size(), 7u);
  EXPECT_EQ(history.prefix(), 5);
  EXPECT_EQ(history.gaps(12), (SlotRanges{{5, 7}, {10, 11}}));
  EXPECT_EQ(history.starts, (std::map<int, Slot>{{1, 0}, {2, 8}}));
  ASSERT_NE(history.at(9), nullptr);
  EXPECT_EQ(history.at(9)->applied.v, 1.0);
  EXPECT_EQ(history.at(6), nullptr);
}

TEST(PartHistory, EqualRowsOfTwoIncarnationsMergeAndDifferentOnesConflict) {
  const std::string dir = test::freshDir("part_conflict");
  ControllerPart row;
  row.slot = 0;
  row.compute_ms = 1.0;
  {
    PartWriter<ControllerPart> first(dir, 1);
    first.write(row);
  }
  row.compute_ms = 7.0;  // wall clock: may differ
  {
    PartWriter<ControllerPart> second(dir, 2);
    second.write(row);
  }
  EXPECT_EQ(readPartHistory<ControllerPart>(dir).rows.size(), 1u);
  row.estimate.x = 0.5;  // a reproducible column: must not differ
  {
    PartWriter<ControllerPart> third(dir, 3);
    third.write(row);
  }
  EXPECT_THROW(readPartHistory<ControllerPart>(dir), PartConflict);
}

TEST(PartHistory, SlotsGoingBackWithinOneFileAreMalformed) {
  const std::string dir = test::freshDir("part_order");
  {
    PartWriter<ActuatorPart> part(dir, 1);
    part.write(actuatorRow(3, 0.0));
    part.write(actuatorRow(2, 0.0));
  }
  EXPECT_THROW(readPartHistory<ActuatorPart>(dir), std::runtime_error);
}

TEST(StallDetector, CountsOnlyGapsInWhichNoThreadTicked) {
  const StallDetector::Clock::time_point t0{};
  StallDetector detector(500ms, t0);
  detector.tick(t0 + 200ms);
  detector.tick(t0 + 400ms);
  detector.tick(t0 + 300ms);  // another thread, slightly behind: ignored
  EXPECT_EQ(detector.takeFrozen(t0 + 400ms), StallDetector::Clock::duration::zero());
  detector.tick(t0 + 3400ms);  // nothing ran for 3 s
  detector.tick(t0 + 3500ms);
  EXPECT_EQ(detector.takeFrozen(t0 + 3500ms), 3000ms);
  EXPECT_EQ(detector.takeFrozen(t0 + 3500ms), StallDetector::Clock::duration::zero());
  detector.tick(t0 + 4000ms);  // exactly the threshold: not a stall
  EXPECT_EQ(detector.takeFrozen(t0 + 4000ms), StallDetector::Clock::duration::zero());
}

TEST(StallDetector, AFreezeBetweenATickAndTheTakeIsFound) {
  // The slot loop ticks, the process is frozen for 2.5 s, and the same
  // thread asks first when it runs again, before any other thread ticks:
  // judged at its `now`, a peer's silence must not include the freeze (a
  // CI run's stalled channel blamed a peer this way).
  const StallDetector::Clock::time_point t0{};
  StallDetector detector(500ms, t0);
  detector.tick(t0 + 100ms);
  EXPECT_EQ(detector.takeFrozen(t0 + 2600ms), 2500ms);
  detector.tick(t0 + 2550ms);  // the heartbeat thread's tick, its time read before the freeze
  EXPECT_EQ(detector.takeFrozen(t0 + 2700ms), StallDetector::Clock::duration::zero());
}

}  // namespace
}  // namespace ugv
