// Reference trajectories: poses from the paper's formulas and feed-forward
// inputs that keep an undisturbed unicycle on them.
#include <gtest/gtest.h>

#include <cmath>

#include "common/angles.hpp"
#include "common/random_streams.hpp"
#include "common/reference.hpp"
#include "common/unicycle.hpp"

namespace ugv {
namespace {

TEST(Reference, CirclePosesAndInputs) {
  const ReferenceTrajectory circle({ReferenceKind::kCircle, 5.0, 50.0, {}});
  const Pose start = circle.poseAt(0.0);
  EXPECT_DOUBLE_EQ(start.x, 5.0);
  EXPECT_DOUBLE_EQ(start.y, 0.0);
  EXPECT_DOUBLE_EQ(start.theta, kPi / 2);
  const Pose quarter = circle.poseAt(12.5);  // phase pi/2
  EXPECT_NEAR(quarter.x, 0.0, 1e-12);
  EXPECT_NEAR(quarter.y, 5.0, 1e-12);
  EXPECT_NEAR(quarter.theta, kPi, 1e-12);
  const Input u = circle.inputAt(3.0);
  EXPECT_NEAR(u.v, 5.0 * 2 * kPi / 50, 1e-12);  // 0.628 m/s
  EXPECT_NEAR(u.omega, 2 * kPi / 50, 1e-12);
}

TEST(Reference, EightStartsAtTheOriginHeadingFortyFiveDegrees) {
  const ReferenceTrajectory eight({ReferenceKind::kEight, 5.0, 50.0, {}});
  const Pose start = eight.poseAt(0.0);
  EXPECT_DOUBLE_EQ(start.x, 0.0);
  EXPECT_DOUBLE_EQ(start.y, 0.0);
  EXPECT_NEAR(start.theta, kPi / 4, 1e-12);
  // x = 5 sin(phi), y = 5 sin(phi) cos(phi) at phi = pi/2: (5, 0), heading -90 deg.
  const Pose right = eight.poseAt(12.5);
  EXPECT_NEAR(right.x, 5.0, 1e-12);
  EXPECT_NEAR(right.y, 0.0, 1e-12);
  EXPECT_NEAR(right.theta, -kPi / 2, 1e-9);
  // Speed at the origin: |d/dt (5 sin, 2.5 sin 2phi)| = 0.1257 * sqrt(25 + 25).
  EXPECT_NEAR(eight.inputAt(0.0).v, 2 * kPi / 50 * std::sqrt(50.0), 1e-12);
}

TEST(Reference, FeedForwardKeepsAnUndisturbedUnicycleOnTheEight) {
  const ReferenceTrajectory eight({ReferenceKind::kEight, 5.0, 50.0, {}});
  Pose s = eight.poseAt(0.0);
  const double ts = 0.001;
  for (int k = 0; k < 10000; ++k) s = stepUnicycle(s, eight.inputAt(k * ts), ts);  // 10 s
  const Pose r = eight.poseAt(10.0);
  EXPECT_NEAR(s.x, r.x, 0.01);  // first-order Euler drift only
  EXPECT_NEAR(s.y, r.y, 0.01);
  EXPECT_NEAR(wrapAngle(s.theta - r.theta), 0.0, 0.01);
}

TEST(Reference, PointIsTheGoalAtRest) {
  const ReferenceTrajectory point({ReferenceKind::kPoint, 5.0, 50.0, {1.5, 1.5, 0.0}});
  EXPECT_DOUBLE_EQ(point.poseAt(7.0).x, 1.5);
  EXPECT_DOUBLE_EQ(point.inputAt(7.0).v, 0.0);
  EXPECT_DOUBLE_EQ(point.inputAt(7.0).omega, 0.0);
}

TEST(Angles, WrapToHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrapAngle(-kPi), kPi);
  EXPECT_NEAR(wrapAngle(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(wrapAngle(-7.0), -7.0 + 2 * kPi, 1e-15);
}

TEST(RandomStreams, SameSeedAndPurposeRepeatOthersDiffer) {
  RandomStream a(1, "plant.disturbance"), b(1, "plant.disturbance"), c(1, "sensor.noise"), d(2, "plant.disturbance");
  for (int i = 0; i < 100; ++i) {
    const double x = a.gaussian(1.0);
    EXPECT_EQ(x, b.gaussian(1.0));
    EXPECT_NE(x, c.gaussian(1.0));
    EXPECT_NE(x, d.gaussian(1.0));
  }
}

}  // namespace
}  // namespace ugv
