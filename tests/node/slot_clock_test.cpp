// SlotClock arithmetic, RealtimeFigures summaries, NetworkTally and CsvWriter's resume
// mode (a restarted process appending to its part).
#include <gtest/gtest.h>

#include <filesystem>

#include "node/csv_part.hpp"
#include "node/network_tally.hpp"
#include "node/slot_clock.hpp"

namespace ugv {
namespace {

TEST(SlotClock, SlotsFollowTheEpoch) {
  const SlotClock clock(1'000'000'000, 0.01);
  EXPECT_EQ(clock.at(0), 1'000'000'000);
  EXPECT_EQ(clock.at(3, 0.8), 1'038'000'000);
  EXPECT_EQ(clock.slotAt(1'000'000'000), 0);
  EXPECT_EQ(clock.slotAt(1'009'999'999), 0);
  EXPECT_EQ(clock.slotAt(1'010'000'000), 1);
  EXPECT_EQ(clock.slotAt(999'999'999), -1);
  EXPECT_EQ(clock.slotAt(980'000'000), -2);
}

TEST(RealtimeFigures, SummarisesLatenciesAndMisses) {
  RealtimeFigures figures;
  for (int i = 1; i <= 100; ++i) figures.addLatency("hop", 0, i * 1'000'000);  // 1..100 ms
  figures.countMiss(7, "control");
  const std::map<std::string, double> summary = figures.summary(0, 200);
  EXPECT_EQ(summary.at("deadline_misses"), 1.0);
  EXPECT_DOUBLE_EQ(summary.at("deadline_miss_fraction"), 0.005);
  EXPECT_EQ(summary.at("control_deadline_misses"), 1.0);
  EXPECT_DOUBLE_EQ(summary.at("hop_latency_ms_median"), 50.0);
  EXPECT_DOUBLE_EQ(summary.at("hop_latency_ms_p99"), 99.0);
  EXPECT_DOUBLE_EQ(summary.at("hop_latency_ms_max"), 100.0);
  EXPECT_EQ(summary.at("hop_samples"), 100.0);
  EXPECT_EQ(summary.at("hop_network_dropped"), 0.0);
  EXPECT_EQ(summary.at("hop_network_late"), 0.0);
  EXPECT_EQ(summary.at("hop_late"), 0.0);
}

// A channel process serves two links: a slot in which both missed their
// deadline is one missed slot, so the fraction never exceeds 1 (two links
// missing every slot used to give 2).
TEST(RealtimeFigures, AMissedSlotCountsOnceWhateverMissedInIt) {
  RealtimeFigures figures;
  for (Slot k = 10; k < 20; ++k) {
    figures.countMiss(k, "s2c");
    figures.countMiss(k, "c2a");
  }
  const std::map<std::string, double> summary = figures.summary(10, 20);
  EXPECT_EQ(summary.at("deadline_misses"), 10.0);
  EXPECT_DOUBLE_EQ(summary.at("deadline_miss_fraction"), 1.0);
  EXPECT_EQ(summary.at("s2c_deadline_misses"), 10.0);
  EXPECT_EQ(summary.at("c2a_deadline_misses"), 10.0);
  // A slot missed but not finished (the process stopped in it) is not one
  // of the slots run.
  EXPECT_EQ(figures.missedSlots(10, 15), 5);
  EXPECT_EQ(figures.missedSlotList(10, 15), (std::vector<Slot>{10, 11, 12, 13, 14}));
}

TEST(RealtimeFigures, ListsTheMissedSlotsOfTheSlotsRunInOrder) {
  RealtimeFigures figures;
  for (Slot k : {42, 7, 19, 7, 3}) figures.countMiss(k, "control");
  EXPECT_EQ(figures.missedSlotList(0, 100), (std::vector<Slot>{3, 7, 19, 42}));
  EXPECT_EQ(figures.missedSlotList(5, 42), (std::vector<Slot>{7, 19}));
  EXPECT_TRUE(figures.missedSlotList(43, 100).empty());
}

TEST(RealtimeFigures, CountsWhatTheNetworkDidPerHop) {
  RealtimeFigures figures;
  figures.countNetworkDropped("sensor_to_channel", 3);
  figures.countNetworkDropped("sensor_to_channel", 1);
  figures.countNetworkLate("channel_to_actuator");
  figures.countLate("channel_to_actuator");
  figures.countLate("channel_to_actuator");
  const std::map<std::string, double> summary = figures.summary(0, 100);
  EXPECT_EQ(summary.at("sensor_to_channel_network_dropped"), 4.0);
  EXPECT_EQ(summary.at("channel_to_actuator_network_late"), 1.0);
  EXPECT_EQ(summary.at("channel_to_actuator_late"), 2.0);
}

TEST(NetworkTally, GapsInTheSequenceNumbersArePacketsLost) {
  NetworkTally tally;
  EXPECT_EQ(tally.arrived(5), 0);  // the first one seen: nothing known before it
  EXPECT_EQ(tally.arrived(6), 0);
  EXPECT_EQ(tally.arrived(9), 2);  // 7 and 8 never came
  tally.restart();                 // a restarted producer numbers from 0 again
  EXPECT_EQ(tally.arrived(0), 0);
  EXPECT_EQ(tally.arrived(2), 1);
  EXPECT_EQ(tally.dropped(), 3);
}

}  // namespace
}  // namespace ugv
