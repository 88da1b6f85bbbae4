// PidAxis and PidController against hand-computed values.
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "common/angles.hpp"
#include "controller/baselines/pid_axis.hpp"
#include "controller/baselines/pid_controller.hpp"

namespace ugv {
namespace {

constexpr double kTs = 0.01;

TEST(PidAxis, ProportionalAndIntegralByHand) {
  PidAxis axis(PidAxisOptions{PidGains{1.0, 0.5, 0.0}, 10.0, 0.0, false});
  // I = 0.2 * 0.1 = 0.02: u = 0.2 + 0.5 * 0.02
  EXPECT_DOUBLE_EQ(axis.update(0.2, 0.1), 0.21);
  // I = 0.04: u = 0.2 + 0.5 * 0.04
  EXPECT_DOUBLE_EQ(axis.update(0.2, 0.1), 0.22);
  EXPECT_DOUBLE_EQ(axis.integral(), 0.04);
}

TEST(PidAxis, DerivativeIsLowPassFiltered) {
  PidAxis unfiltered(PidAxisOptions{PidGains{0.0, 0.0, 1.0}, 10.0, 0.0, false});
  PidAxis filtered(PidAxisOptions{PidGains{0.0, 0.0, 1.0}, 10.0, 0.1, false});
  EXPECT_DOUBLE_EQ(unfiltered.update(0.0, kTs), 0.0);  // no previous error: D = 0
  EXPECT_DOUBLE_EQ(filtered.update(0.0, kTs), 0.0);
  // de/dt = 0.01 / 0.01 = 1; filtered D = 0.01 / (0.1 + 0.01) * 1.
  EXPECT_DOUBLE_EQ(unfiltered.update(0.01, kTs), 1.0);
  EXPECT_NEAR(filtered.update(0.01, kTs), 0.01 / 0.11, 1e-12);
}

TEST(PidAxis, AngularErrorDifferenceIsWrapped) {
  PidAxis axis(PidAxisOptions{PidGains{0.0, 0.0, 1.0}, 10.0, 0.0, true});
  axis.update(kPi - 0.01, kTs);
  // From pi - 0.01 to -pi + 0.01 is +0.02 rad, not -2 pi + 0.02.
  EXPECT_NEAR(axis.update(-kPi + 0.01, kTs), 2.0, 1e-9);
}

TEST(PidAxis, OutputIsClamped) {
  PidAxis axis(PidAxisOptions{PidGains{10.0, 0.0, 0.0}, 1.0, 0.0, false});
  EXPECT_DOUBLE_EQ(axis.update(0.5, kTs), 1.0);
  EXPECT_DOUBLE_EQ(axis.update(-0.5, kTs), -1.0);
  EXPECT_DOUBLE_EQ(axis.update(0.05, kTs), 0.5);
}

TEST(PidAxis, AntiWindupStopsIntegratingInSaturation) {
  PidAxis axis(PidAxisOptions{PidGains{0.0, 1.0, 0.0}, 1.0, 0.0, false});
  EXPECT_DOUBLE_EQ(axis.update(1.0, 0.5), 0.5);
  EXPECT_DOUBLE_EQ(axis.update(1.0, 0.5), 1.0);
  for (int i = 0; i < 10; ++i) EXPECT_DOUBLE_EQ(axis.update(1.0, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(axis.integral(), 1.0);  // not 6.0
  // The first opposite error leaves saturation at once: I = 1 - 0.1 * 0.5.
  EXPECT_DOUBLE_EQ(axis.update(-0.1, 0.5), 0.95);
}

TEST(PidAxis, RejectsInvalidOptions) {
  EXPECT_THROW(PidAxis(PidAxisOptions{PidGains{-1.0, 0.0, 0.0}, 1.0, 0.0, false}), std::invalid_argument);
  EXPECT_THROW(PidAxis(PidAxisOptions{PidGains{1.0, 0.0, 0.0}, 0.0, 0.0, false}), std::invalid_argument);
  EXPECT_THROW(PidAxis(PidAxisOptions{PidGains{1.0, 0.0, 0.0}, 1.0, -0.1, false}), std::invalid_argument);
}

// A resting goal at (1.5, 1.5); the robot starts at the origin heading 0.
ReferenceTrajectory pointReference() {
  ReferenceOptions r;
  r.kind = ReferenceKind::kPoint;
  r.goal = Pose{1.5, 1.5, 0.0};
  return ReferenceTrajectory(r);
}

PidOptions proportional(double kp_d, double kp_h) {
  PidOptions o;
  o.ts_s = kTs;
  o.sequence_length = 7;
  o.distance = PidGains{kp_d, 0.0, 0.0};
  o.heading = PidGains{kp_h, 0.0, 0.0};
  return o;
}

// The robot read at (0.5, 0): range 0.5, bearing 0.
SensorReading readingAt(Slot j) { return SensorReading{j, RangeBearing{0.5, 0.0}, {}}; }

TEST(PidController, CommandForHandComputedError) {
  PidController pid(proportional(0.5, 2.0), Pose{0.0, 0.0, 0.0}, pointReference());
  const SensorReading z = readingAt(0);
  const ControlDecision d = pid.step(0, &z);
  // r - p = (1, 1.5), theta = 0: alpha = atan2(1.5, 1), e_d = |r - p| cos(alpha) = 1.
  const double alpha = std::atan2(1.5, 1.0);
  ASSERT_EQ(d.sequence.inputs.size(), 7u);
  EXPECT_EQ(d.sequence.generation_slot, 0);
  for (const Input& u : d.sequence.inputs) {
    EXPECT_NEAR(u.v, 0.5 * 1.0, 1e-12);
    EXPECT_NEAR(u.omega, 2.0 * alpha, 1e-12);
  }
  EXPECT_EQ(d.status_code, static_cast<int>(PidStatus::kUpdated));
  EXPECT_DOUBLE_EQ(d.estimate.x, 0.5);
  EXPECT_DOUBLE_EQ(d.estimate.y, 0.0);
}

TEST(PidController, OutputsClampedToRobotLimits) {
  PidController pid(proportional(10.0, 10.0), Pose{0.0, 0.0, 0.0}, pointReference());
  const SensorReading z = readingAt(0);
  const Input u = pid.step(0, &z).sequence.inputs.front();
  EXPECT_DOUBLE_EQ(u.v, 1.0);
  EXPECT_DOUBLE_EQ(u.omega, degToRad(140.0));
}

TEST(PidController, HoldsLastCommandThroughDropouts) {
  PidController pid(proportional(0.5, 2.0), Pose{0.0, 0.0, 0.0}, pointReference());
  const SensorReading z = readingAt(0);
  const Input sent = pid.step(0, &z).sequence.inputs.front();
  for (Slot k = 1; k <= 3; ++k) {
    const ControlDecision d = pid.step(k, nullptr);
    EXPECT_EQ(d.status_code, static_cast<int>(PidStatus::kHeld));
    EXPECT_EQ(d.sequence.generation_slot, k);
    EXPECT_DOUBLE_EQ(d.sequence.inputs.front().v, sent.v);
    EXPECT_DOUBLE_EQ(d.sequence.inputs.back().omega, sent.omega);
    // Position held; heading dead-reckoned with the held yaw rate.
    EXPECT_DOUBLE_EQ(d.estimate.x, 0.5);
    EXPECT_NEAR(d.estimate.theta, static_cast<double>(k) * kTs * sent.omega, 1e-12);
  }
}

TEST(PidController, StandsStillBeforeTheFirstReading) {
  PidController pid(proportional(0.5, 2.0), Pose{0.0, 0.0, 0.0}, pointReference());
  const Input u = pid.step(0, nullptr).sequence.inputs.front();
  EXPECT_EQ(u.v, 0.0);
  EXPECT_EQ(u.omega, 0.0);
}

TEST(PidController, IntegralSpansTheHeldSlots) {
  PidOptions o = proportional(0.0, 0.0);
  o.distance.ki = 1.0;
  PidController pid(o, Pose{0.0, 0.0, 0.0}, pointReference());
  const SensorReading z0 = readingAt(0);
  EXPECT_DOUBLE_EQ(pid.step(0, &z0).sequence.inputs.front().v, 0.0);  // dt = 0 at the first run
  for (Slot k = 1; k < 5; ++k) pid.step(k, nullptr);
  const SensorReading z5 = readingAt(5);
  // e_d = 1 (heading stays 0: omega = 0), integrated over the 5 slots since slot 0.
  EXPECT_NEAR(pid.step(5, &z5).sequence.inputs.front().v, 1.0 * 5 * kTs, 1e-12);
}

TEST(PidController, StaleReadingIsUsedAsCurrent) {
  ReferenceOptions r;  // circle: the reference moves, so its time matters
  PidController pid(proportional(0.5, 0.5), Pose{5.0, 0.0, kPi / 2}, ReferenceTrajectory(r));
  for (Slot k = 0; k < 5; ++k) pid.step(k, nullptr);
  const SensorReading z{2, RangeBearing{4.9, 0.01}, {}};  // generated at slot 2, arrives at 5
  const ControlDecision d = pid.step(5, &z);
  const Pose p{4.9 * std::cos(0.01), 4.9 * std::sin(0.01), kPi / 2};  // nothing moved: omega was 0
  const Pose ref = ReferenceTrajectory(r).poseAt(5 * kTs);              // the reference now, not at 2
  const double alpha = wrapAngle(std::atan2(ref.y - p.y, ref.x - p.x) - p.theta);
  EXPECT_NEAR(d.sequence.inputs.front().v, 0.5 * std::hypot(ref.x - p.x, ref.y - p.y) * std::cos(alpha), 1e-12);
  EXPECT_NEAR(d.sequence.inputs.front().omega, 0.5 * alpha, 1e-12);
}

}  // namespace
}  // namespace ugv
