// RunWatch: roles by name with their latest state, topic rates, the run's
// slot, and the tracking error of readings against the reference.
#include "monitor/run_watch.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ugv {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(RunWatch, NothingHeardIsReportedAsSuch) {
  const RunWatch watch(7, {"a", "b"}, 0);
  const RunSnapshot s = watch.snapshot(2000 * kMs);
  EXPECT_FALSE(s.heard());
  EXPECT_FALSE(s.slot.has_value());
  ASSERT_EQ(s.topics.size(), 2u);
  EXPECT_NE(formatSnapshot(s).find("DDS domain 7, listened 2.0 s"), std::string::npos);
}

TEST(RunWatch, KeepsTheLatestStateOfEachRoleAndTheHighestSlot) {
  RunWatch watch(3, {"ugv/x"}, 0);
  watch.peerStatus("sensor", "0102", "READY", 0, 10 * kMs);
  watch.peerStatus("sensor", "0102", "RUNNING", 40, 500 * kMs);
  watch.peerStatus("actuator", "0304", "RUNNING", 38, 600 * kMs);
  for (int i = 0; i < 50; ++i) watch.sample("ugv/x", 100 + i, 0xabc, (100 + 20 * i) * kMs);
  watch.sample("ugv/other", 500, 0xabc, 1000 * kMs);  // not watched: counts for the slot only
  const RunSnapshot s = watch.snapshot(1100 * kMs);
  ASSERT_EQ(s.roles.size(), 2u);
  EXPECT_EQ(s.roles[0].role, "actuator");
  EXPECT_EQ(s.roles[1].state, "RUNNING");
  EXPECT_EQ(s.roles[1].slot, 40);
  EXPECT_NEAR(s.roles[1].age_s, 0.6, 1e-12);
  EXPECT_EQ(*s.slot, 500);
  EXPECT_EQ(*s.run_id, 0xabcu);
  EXPECT_NEAR(*s.topics[0].rate_hz, 50.0, 1e-9);  // every 20 ms
  EXPECT_EQ(s.topics[0].samples, 50);
  EXPECT_TRUE(s.heard());
  const std::string text = formatSnapshot(s);
  EXPECT_NE(text.find("actuator"), std::string::npos);
  EXPECT_NE(text.find("50.0 Hz"), std::string::npos) << text;
}

TEST(RunWatch, TrackingErrorIsTheMeanDistanceOfTheLastSecondsReadings) {
  ReferenceOptions point;
  point.kind = ReferenceKind::kPoint;
  point.goal = Pose{3.0, 4.0, 0.0};
  RunWatch watch(0, {}, 0, ReferenceTrajectory(point), 0.01);
  watch.reading(1, RangeBearing{5.0, std::atan2(4.0, 3.0)}, 0);          // at the goal: 0 m (dropped later)
  watch.reading(2, RangeBearing{4.0, 0.0}, 1500 * kMs);                  // (4, 0): sqrt(1 + 16)
  watch.reading(3, RangeBearing{3.0, std::atan2(4.0, 0.0)}, 1600 * kMs);  // (0, 3): sqrt(9 + 1)
  const RunSnapshot s = watch.snapshot(1700 * kMs);
  ASSERT_TRUE(s.tracking_error_m.has_value());
  EXPECT_NEAR(*s.tracking_error_m, (std::sqrt(17.0) + std::sqrt(10.0)) / 2, 1e-12);
  EXPECT_FALSE(RunWatch(0, {}, 0).snapshot(0).tracking_error_m.has_value());
}

}  // namespace
}  // namespace ugv
