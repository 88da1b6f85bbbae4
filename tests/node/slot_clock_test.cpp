// SlotClock arithmetic and RealtimeFigures summaries.
#include <gtest/gtest.h>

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
  figures.countMiss();
  const std::map<std::string, double> summary = figures.summary(200);
  EXPECT_EQ(summary.at("deadline_misses"), 1.0);
  EXPECT_DOUBLE_EQ(summary.at("deadline_miss_fraction"), 0.005);
  EXPECT_DOUBLE_EQ(summary.at("hop_latency_ms_median"), 50.0);
  EXPECT_DOUBLE_EQ(summary.at("hop_latency_ms_p99"), 99.0);
  EXPECT_DOUBLE_EQ(summary.at("hop_latency_ms_max"), 100.0);
  EXPECT_EQ(summary.at("hop_samples"), 100.0);
}

}  // namespace
}  // namespace ugv
