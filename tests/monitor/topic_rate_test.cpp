// TopicRate on hand-made arrival times: the rate and age a reader of them
// would compute by hand.
#include "monitor/topic_rate.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace ugv {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(TopicRate, NothingYetIsUnknown) {
  const TopicRate rate;
  EXPECT_FALSE(rate.rateHz(5 * kMs).has_value());
  EXPECT_FALSE(rate.ageS(5 * kMs).has_value());
  EXPECT_EQ(rate.samples(), 0);
}

TEST(TopicRate, EveryTenMillisecondsIsAHundredHertz) {
  TopicRate rate;
  for (int i = 0; i <= 300; ++i) rate.record(i * 10 * kMs);
  // Window (2.0 s, 3.0 s]: arrivals at 2.01 ... 3.00 s, 100 of them, 99 gaps of 10 ms.
  EXPECT_NEAR(*rate.rateHz(3000 * kMs), 100.0, 1e-9);
  EXPECT_NEAR(*rate.ageS(3004 * kMs), 0.004, 1e-12);
  EXPECT_EQ(rate.samples(), 301);
}

TEST(TopicRate, UnevenArrivalsGiveTheMeanFrequency) {
  TopicRate rate(500 * kMs);
  for (std::int64_t t : {0, 100, 150, 400}) rate.record(t * kMs);
  // All four in (-0.1 s, 0.4 s]: 3 gaps over 0.4 s.
  EXPECT_NEAR(*rate.rateHz(400 * kMs), 7.5, 1e-12);
  // At 0.62 s only 0.15 and 0.4 s remain: one gap of 0.25 s.
  EXPECT_NEAR(*rate.rateHz(620 * kMs), 4.0, 1e-12);
}

TEST(TopicRate, AStoppedStreamFallsToZeroAndAges) {
  TopicRate rate;
  for (int i = 0; i < 100; ++i) rate.record(i * 10 * kMs);
  EXPECT_GT(*rate.rateHz(990 * kMs), 99.0);
  EXPECT_EQ(*rate.rateHz(2500 * kMs), 0.0);  // nothing in (1.5 s, 2.5 s]
  EXPECT_NEAR(*rate.ageS(2500 * kMs), 1.51, 1e-12);
}

TEST(TopicRate, RejectsAnEmptyWindow) { EXPECT_THROW(TopicRate(0), std::invalid_argument); }

}  // namespace
}  // namespace ugv
