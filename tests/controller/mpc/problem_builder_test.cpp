// Problem building on hand-worked cases: the reachable retreat, pruning of
// obstacle constraints that cannot become active, the retreat asked for
// from inside the margin, and the reference's unwrapped headings.
#include <gtest/gtest.h>

#include <cmath>

#include "common/angles.hpp"
#include "controller/mpc/problem_builder.hpp"

namespace ugv {
namespace {

const std::vector<int> kOffsets{0, 5, 10, 20, 40, 60, 80, 100};  // the default grid's nodes

TEST(ProblemBuilder, ReachableRetreatAlignedAndSideOn) {
  const InputLimits paper;  // 1 m/s, 140 deg/s
  const Obstacle o{0, 0.0, 0.0, 0.0, 0.0, 0.2};
  // Backward axis pointing away (robot at (1, 0) facing the obstacle): V t.
  EXPECT_NEAR(reachableRetreat(Pose{1.0, 0.0, kPi}, o, 0.3, paper), 0.3, 1e-12);
  // Side-on: it must turn first: V/W (1 - cos(W t)) = 12.16 mm at 0.1 s.
  EXPECT_NEAR(reachableRetreat(Pose{1.0, 0.0, kPi / 2}, o, 0.1, paper), 0.0121566394, 1e-9);
}

TEST(ProblemBuilder, PrunesConstraintsThatCannotBecomeActive) {
  MpcProblemOptions options;  // safety radius 0.54 m, prune margin 0.25 m
  const InputLimits paper;
  // 10 m away: never reachable within 1 s.
  EXPECT_TRUE(obstacleConstraints(Pose{}, {{0, 10.0, 0.0, 0.0, 0.0, 0.2}}, kOffsets, options, paper).empty());
  // 1.5 m away: the gap 1.5 - 0.74 = 0.76 m is within V t + 0.25 from t = 0.51 s,
  // so nodes 5, 6 and 7 (0.6, 0.8, 1.0 s) keep a constraint of 0.74 m.
  const auto kept = obstacleConstraints(Pose{}, {{0, 1.5, 0.0, 0.0, 0.0, 0.2}}, kOffsets, options, paper);
  ASSERT_EQ(kept.size(), 3u);
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(kept[j].node, 5 + j);
    EXPECT_DOUBLE_EQ(kept[j].min_distance, 0.74);
    EXPECT_DOUBLE_EQ(kept[j].x, 1.5);
  }
}

TEST(ProblemBuilder, FromInsideTheMarginAsksForAQuarterOfTheReachableRetreat) {
  MpcProblemOptions options;
  const InputLimits paper;
  // 0.5 m from an obstacle whose inflated disc is 0.74 m, facing away: node 1
  // (0.05 s) must be 0.5 + 0.25 * 0.05 = 0.5125 m off; node 7 (1 s) at most 0.74.
  const auto kept = obstacleConstraints(Pose{0.5, 0.0, 0.0}, {{0, 0.0, 0.0, 0.0, 0.0, 0.2}}, kOffsets, options, paper);
  ASSERT_EQ(kept.size(), 7u);
  EXPECT_NEAR(kept.front().min_distance, 0.5125, 1e-12);
  EXPECT_DOUBLE_EQ(kept.back().min_distance, 0.74);
}

TEST(ProblemBuilder, ReferenceHeadingsUnwrapNearTheRobotsHeading) {
  // A point goal at heading 179 deg seen from a robot at -179 deg: the
  // reference is unwrapped to -181 deg, 2 deg from the robot, not 358.
  const ReferenceTrajectory goal({ReferenceKind::kPoint, 5.0, 50.0, {1.0, 1.0, degToRad(179.0)}});
  std::vector<Pose> states;
  std::vector<Input> inputs;
  referenceAtNodes(goal, 0, 0.01, kOffsets, degToRad(-179.0), states, inputs);
  ASSERT_EQ(states.size(), kOffsets.size());
  ASSERT_EQ(inputs.size(), kOffsets.size() - 1);
  for (const Pose& r : states) EXPECT_NEAR(r.theta, degToRad(-181.0), 1e-12);
  for (const Input& u : inputs) EXPECT_EQ(u.v, 0.0);
}

}  // namespace
}  // namespace ugv
