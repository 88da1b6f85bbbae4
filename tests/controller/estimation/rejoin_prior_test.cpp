// The plan checkpoint and the prior carried forward from it: the text reads
// back bit for bit and anything else is refused; the carried pose and
// covariance are the Euler steps and the EKF's process noise worked out by
// hand.
#include <gtest/gtest.h>

#include <cmath>

#include "controller/estimation/rejoin_prior.hpp"

namespace ugv {
namespace {

PlanCheckpoint checkpoint() {
  PlanCheckpoint c;
  c.run_id = 0xfedcba9876543210u;
  c.slot = 1200;
  c.estimate = Pose{1.0, 2.0, 0.0};
  c.covariance = {0.0009, 0.0001, 0.0, 0.0001, 0.0004, 0.0, 0.0, 0.0, 0.0025};
  for (int i = 0; i < 30; ++i) c.plan.push_back(Input{0.5, 0.0});
  return c;
}

TEST(PlanCheckpoint, ReadsBackBitForBit) {
  PlanCheckpoint c = checkpoint();
  c.estimate = Pose{1.0 / 3.0, -2.0e-17, 3.141592653589793};
  c.plan[7] = Input{0.1 + 0.2, -1.0 / 7.0};
  const std::optional<PlanCheckpoint> back = parsePlanCheckpoint(formatPlanCheckpoint(c));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->run_id, c.run_id);
  EXPECT_EQ(back->slot, c.slot);
  EXPECT_EQ(back->estimate.x, c.estimate.x);
  EXPECT_EQ(back->estimate.y, c.estimate.y);
  EXPECT_EQ(back->estimate.theta, c.estimate.theta);
  EXPECT_EQ(back->covariance, c.covariance);
  ASSERT_EQ(back->plan.size(), c.plan.size());
  for (std::size_t i = 0; i < c.plan.size(); ++i) {
    EXPECT_EQ(back->plan[i].v, c.plan[i].v) << i;
    EXPECT_EQ(back->plan[i].omega, c.plan[i].omega) << i;
  }
}

TEST(PlanCheckpoint, RefusesAnythingButAWholeLine) {
  const std::string good = formatPlanCheckpoint(checkpoint());
  EXPECT_FALSE(parsePlanCheckpoint(""));
  EXPECT_FALSE(parsePlanCheckpoint(good.substr(0, good.size() / 2)));  // cut short
  EXPECT_FALSE(parsePlanCheckpoint(good.substr(0, good.size() - 5)));  // without its end
  EXPECT_FALSE(parsePlanCheckpoint(good + "0.5"));                     // more after the end
  EXPECT_FALSE(parsePlanCheckpoint("slot 3\n"));
  std::string other = good;
  other.replace(0, 15, "plan_checkpoinx");  // another tag
  EXPECT_FALSE(parsePlanCheckpoint(other));
  PlanCheckpoint bad = checkpoint();
  bad.covariance[8] = -1e-6;  // a negative variance
  EXPECT_FALSE(parsePlanCheckpoint(formatPlanCheckpoint(bad)));
  bad = checkpoint();
  bad.plan[3].omega = std::nan("");
  EXPECT_FALSE(parsePlanCheckpoint(formatPlanCheckpoint(bad)));
  bad = checkpoint();
  bad.slot = -4;
  EXPECT_FALSE(parsePlanCheckpoint(formatPlanCheckpoint(bad)));
}

TEST(CarryForward, FollowsThePlanThenStandsWithTheProcessNoiseOfEverySlot) {
  const EkfOptions ekf;  // sigma_v 0.005 m/s, sigma_omega 0.0349 rad/s, Ts 10 ms
  const PlanCheckpoint c = checkpoint();
  // 30 slots at 0.5 m/s along x, then the plan has run out: 20 slots stopped.
  const std::optional<InformedPrior> prior = carryForward(c, c.slot + 50, ekf);
  ASSERT_TRUE(prior);
  EXPECT_NEAR(prior->pose.x, 1.0 + 30 * 0.5 * 0.01, 1e-12);
  EXPECT_NEAR(prior->pose.y, 2.0, 1e-12);
  EXPECT_NEAR(prior->pose.theta, 0.0, 1e-12);
  // Heading 0 throughout: x takes the speed noise (Ts sigma_v)^2 each slot and
  // no heading coupling; theta takes (Ts sigma_omega)^2 each slot.
  EXPECT_NEAR(prior->std[0], std::sqrt(0.0009 + 50 * std::pow(0.01 * 0.005, 2)), 1e-12);
  EXPECT_NEAR(prior->std[2], std::sqrt(0.0025 + 50 * std::pow(0.01 * 0.0349, 2)), 1e-12);
  // y takes the heading's variance times the square of the distance driven
  // (0.15 m), to first order (theta's own growth over those slots is 0.1 %).
  EXPECT_NEAR(prior->std[1], std::sqrt(0.0004 + std::pow(0.15 * 0.05, 2)), 1e-5);
}

TEST(CarryForward, TurnsAsThePlanTurns) {
  PlanCheckpoint c = checkpoint();
  c.plan.assign(10, Input{0.0, 1.0});  // 1 rad/s for 0.1 s, standing
  const std::optional<InformedPrior> prior = carryForward(c, c.slot + 40, EkfOptions{});
  ASSERT_TRUE(prior);
  EXPECT_NEAR(prior->pose.theta, 0.1, 1e-12);
  EXPECT_NEAR(prior->pose.x, 1.0, 1e-12);
}

TEST(CarryForward, OnlyForward) {
  const PlanCheckpoint c = checkpoint();
  EXPECT_FALSE(carryForward(c, c.slot, EkfOptions{}));
  EXPECT_FALSE(carryForward(c, c.slot - 10, EkfOptions{}));
}

}  // namespace
}  // namespace ugv
