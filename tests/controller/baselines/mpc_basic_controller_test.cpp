// RawLocalizer (the baselines' position inversion and heading dead reckoning)
// by hand, and MpcBasicController's use of it: exactly the planner, fed the raw
// estimate and the reading's obstacles as they are.
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "common/angles.hpp"
#include "controller/baselines/mpc_basic_controller.hpp"
#include "controller/estimation/raw_localizer.hpp"

namespace ugv {
namespace {

constexpr double kTs = 0.01;

RawLocalizerOptions localizerOptions(StaleHandling stale, const Pose& initial = Pose{0.0, 0.0, 0.3}) {
  RawLocalizerOptions o;
  o.ts_s = kTs;
  o.initial_pose = initial;
  o.stale = stale;
  return o;
}

TEST(RawLocalizer, InvertsRangeBearingAndDeadReckonsHeading) {
  RawLocalizer loc(localizerOptions(StaleHandling::kAsCurrent));
  EXPECT_DOUBLE_EQ(loc.pose().theta, 0.3);  // the initial heading
  ASSERT_EQ(loc.fuse(RangeBearing{2.0, kPi / 6}, 0, 0), LocalizeStatus::kApplied);
  EXPECT_NEAR(loc.pose().x, std::sqrt(3.0), 1e-12);  // 2 cos 30 deg
  EXPECT_NEAR(loc.pose().y, 1.0, 1e-12);             // 2 sin 30 deg
  for (Slot k = 0; k < 3; ++k) ASSERT_EQ(loc.commit(k, Input{0.7, 1.0}), LocalizeStatus::kApplied);
  // theta = 0.3 + 3 * 0.01 * 1.0; the position is held (the speed is not used).
  EXPECT_NEAR(loc.pose().theta, 0.33, 1e-12);
  EXPECT_NEAR(loc.pose().x, std::sqrt(3.0), 1e-12);
  EXPECT_EQ(loc.slot(), 3);
}

TEST(RawLocalizer, AsCurrentTakesAStaleReadingAsNow) {
  RawLocalizer loc(localizerOptions(StaleHandling::kAsCurrent));
  for (Slot k = 0; k < 5; ++k) loc.commit(k, Input{1.0, 0.0});
  ASSERT_EQ(loc.fuse(RangeBearing{1.0, 0.0}, 1, 5), LocalizeStatus::kApplied);
  EXPECT_DOUBLE_EQ(loc.pose().x, 1.0);  // not rolled forward by the 4 slots at 1 m/s
  EXPECT_DOUBLE_EQ(loc.pose().y, 0.0);
}

TEST(RawLocalizer, PredictRollsAStaleReadingForward) {
  RawLocalizer loc(localizerOptions(StaleHandling::kPredict, Pose{0.0, 0.0, 0.0}));
  loc.commit(0, Input{1.0, 10.0});  // theta_1 = 0.1
  loc.commit(1, Input{1.0, 10.0});  // theta_2 = 0.2
  // Without a reading the pose is predicted: s_2 = f(f(s_0, u_0), u_1).
  EXPECT_NEAR(loc.pose().x, 0.01 + 0.01 * std::cos(0.1), 1e-15);
  EXPECT_NEAR(loc.pose().theta, 0.2, 1e-15);
  // z_1 = (1, pi/2) -> (0, 1) at slot 1 with theta_1 = 0.1, then one step with u_1.
  ASSERT_EQ(loc.fuse(RangeBearing{1.0, kPi / 2}, 1, 2), LocalizeStatus::kApplied);
  EXPECT_NEAR(loc.pose().x, 0.01 * std::cos(0.1), 1e-15);
  EXPECT_NEAR(loc.pose().y, 1.0 + 0.01 * std::sin(0.1), 1e-15);
  EXPECT_NEAR(loc.pose().theta, 0.2, 1e-15);
}

TEST(RawLocalizer, RefusesOldFutureAndWrongSlot) {
  RawLocalizerOptions o = localizerOptions(StaleHandling::kPredict);
  o.history_slots = 2;
  RawLocalizer loc(o);
  for (Slot k = 0; k < 3; ++k) loc.commit(k, Input{});
  EXPECT_EQ(loc.fuse(RangeBearing{1.0, 0.0}, 0, 3), LocalizeStatus::kTooOld);
  EXPECT_EQ(loc.fuse(RangeBearing{1.0, 0.0}, 1, 3), LocalizeStatus::kApplied);
  EXPECT_EQ(loc.fuse(RangeBearing{1.0, 0.0}, 4, 3), LocalizeStatus::kFromFuture);
  EXPECT_EQ(loc.fuse(RangeBearing{1.0, 0.0}, 2, 2), LocalizeStatus::kWrongSlot);
  EXPECT_EQ(loc.commit(5, Input{}), LocalizeStatus::kWrongSlot);
  EXPECT_THROW(RawLocalizer(RawLocalizerOptions{0.0, Pose{}, StaleHandling::kPredict, 1}), std::invalid_argument);
}

TEST(MpcBasicController, PlansFromTheRawEstimateAndTheObstaclesAsRead) {
  ReferenceOptions circle;
  const ReferenceTrajectory ref(circle);
  const Pose initial{5.0, 0.0, kPi / 2};
  const MpcOptions mpc;
  MpcBasicController basic(initial, mpc, ref);
  MpcPlanner twin(mpc, ref);  // the same planner, driven by hand

  // A reading generated 3 slots before it arrives, with a moving obstacle.
  const Obstacle moving{0, 6.0, 1.0, kPi, 0.5, 0.2};
  const SensorReading z{0, RangeBearing{5.05, 0.02}, {moving}};
  for (Slot k = 0; k < 3; ++k) {
    const ControlDecision d = basic.step(k, nullptr);
    twin.plan(k, d.estimate, {});
  }
  const double theta = basic.localizer().pose().theta;
  const ControlDecision d = basic.step(3, &z);
  const Pose expected{5.05 * std::cos(0.02), 5.05 * std::sin(0.02), theta};
  EXPECT_DOUBLE_EQ(d.estimate.x, expected.x);
  EXPECT_DOUBLE_EQ(d.estimate.y, expected.y);
  EXPECT_DOUBLE_EQ(d.estimate.theta, expected.theta);
  // The obstacle is planned around where it was read, not extrapolated by 3 slots.
  const MpcPlan plan = twin.plan(3, expected, {moving});
  ASSERT_EQ(d.sequence.inputs.size(), plan.slot_inputs.size());
  for (std::size_t i = 0; i < plan.slot_inputs.size(); ++i) {
    EXPECT_DOUBLE_EQ(d.sequence.inputs[i].v, plan.slot_inputs[i].v);
    EXPECT_DOUBLE_EQ(d.sequence.inputs[i].omega, plan.slot_inputs[i].omega);
  }
  EXPECT_EQ(d.status, toString(plan.status));
  // Heading advanced with the first input sent, nothing else.
  EXPECT_NEAR(basic.localizer().pose().theta, theta + kTs * d.sequence.inputs[0].omega, 1e-15);
}

}  // namespace
}  // namespace ugv
