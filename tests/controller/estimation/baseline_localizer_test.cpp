#include "controller/estimation/baseline_localizer.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace ugv {
namespace {

RawLocalizerOptions rawOptions() {
  RawLocalizerOptions o;
  o.ts_s = 0.1;
  o.initial_pose = Pose{1.0, 0.0, 0.0};
  return o;
}

// The EKF of the EKF tests' OneUpdateByHand: P0 = 0.01 I, R = 0.01 I at (1, 0).
StateEstimatorOptions ekfOptions() {
  StateEstimatorOptions o;
  o.ekf.ts_s = 0.1;
  o.ekf.initial_pose = Pose{1.0, 0.0, 0.0};
  o.ekf.initial_std = {0.1, 0.1, 0.1};
  o.ekf.range_std = 0.1;
  o.ekf.bearing_std = 0.1;
  return o;
}

TEST(BaselineLocalizer, RawTakesTheReadingAsThePosition) {
  BaselineLocalizer raw(rawOptions(), std::nullopt);
  EXPECT_FALSE(raw.usesEkf());
  EXPECT_TRUE(raw.fuse(RangeBearing{1.2, 0.1}, 0, 0));
  EXPECT_NEAR(raw.pose().x, 1.2 * std::cos(0.1), 1e-15);
  EXPECT_NEAR(raw.pose().y, 1.2 * std::sin(0.1), 1e-15);
}

// K = 0.5 I on the position: half-way from (1, 0) to the reading's
// linearised (1.2, 0.1): (1.1, 0.05).
TEST(BaselineLocalizer, EkfFusesTheReadingAsThePapersFilterDoes) {
  BaselineLocalizer ekf(rawOptions(), ekfOptions());
  EXPECT_TRUE(ekf.usesEkf());
  EXPECT_TRUE(ekf.fuse(RangeBearing{1.2, 0.1}, 0, 0));
  EXPECT_NEAR(ekf.pose().x, 1.1, 1e-15);
  EXPECT_NEAR(ekf.pose().y, 0.05, 1e-15);
}

// The first input sent, 1 m/s and 0.5 rad/s for 0.1 s: the raw localiser
// holds its position until the next reading and dead-reckons the heading;
// the EKF predicts both.
TEST(BaselineLocalizer, CommitAdvancesWithTheFirstInputSent) {
  const ControlSequence sent{0, {Input{1.0, 0.5}, Input{0.0, 0.0}}};
  BaselineLocalizer raw(rawOptions(), std::nullopt), ekf(rawOptions(), ekfOptions());
  raw.commit(0, sent);
  ekf.commit(0, sent);
  EXPECT_EQ(raw.pose().x, 1.0);
  EXPECT_NEAR(raw.pose().theta, 0.05, 1e-15);
  EXPECT_NEAR(ekf.pose().x, 1.1, 1e-15);
  EXPECT_NEAR(ekf.pose().theta, 0.05, 1e-15);
  // A reading from the future is refused by both.
  EXPECT_FALSE(raw.fuse(RangeBearing{1.0, 0.0}, 5, 1));
  EXPECT_FALSE(ekf.fuse(RangeBearing{1.0, 0.0}, 5, 1));
}

}  // namespace
}  // namespace ugv
