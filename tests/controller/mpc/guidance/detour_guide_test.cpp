// The detour guide on a disc straight between the robot and its target,
// worked by hand: robot at the origin, target (2, 0), disc at (1, 0) of
// inflated radius 0.5. The waypoint circle has radius max(0.5 + 0.08, 1) = 1
// (the robot's own distance), the tangent angle acos(0.58) = 54.5 deg is less
// than the 60 deg lead, so the waypoints are 60 deg either side of the
// robot's angle (180 deg) around the disc: (0.5, +-0.866).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "controller/mpc/guidance/detour_guide.hpp"

namespace ugv {
namespace {

const GuideDisc kDisc{7, 1.0, 0.0, 0.5};
const Pose kTarget{2.0, 0.0, 0.3};

TEST(DetourGuide, TargetStraightBehindADiscGoesTheWayTheRobotFaces) {
  DetourGuide up;
  const Pose aim = up.guide(Pose{0.0, 0.0, 0.1}, kTarget, {kDisc});  // faces slightly up: (0.5, 0.866)
  EXPECT_NEAR(aim.x, 0.5, 1e-12);
  EXPECT_NEAR(aim.y, std::sqrt(3.0) / 2, 1e-12);
  EXPECT_DOUBLE_EQ(aim.theta, 0.3);  // the heading is the target's
  DetourGuide down;
  EXPECT_NEAR(down.guide(Pose{0.0, 0.0, -0.1}, kTarget, {kDisc}).y, -std::sqrt(3.0) / 2, 1e-12);
}

TEST(DetourGuide, KeepsItsSideWhileTheDiscBlocksAndForgetsItAfter) {
  DetourGuide guide;
  EXPECT_GT(guide.guide(Pose{0.0, 0.0, 0.1}, kTarget, {kDisc}).y, 0.0);
  guide.endSlot();
  // Now facing down: a fresh guide would go below, this one keeps its side.
  EXPECT_GT(guide.guide(Pose{0.0, 0.0, -0.1}, kTarget, {kDisc}).y, 0.0);
  guide.endSlot();
  guide.endSlot();  // a slot in which the disc blocked nothing: forgotten
  EXPECT_LT(guide.guide(Pose{0.0, 0.0, -0.1}, kTarget, {kDisc}).y, 0.0);
}

TEST(DetourGuide, FreeWayAndDisabledLeaveTheTarget) {
  DetourGuide guide;
  const Pose free_target{0.0, 2.0, 0.0};  // the segment to it passes 1 m from the disc
  const Pose aim = guide.guide(Pose{0.0, 0.0, 0.0}, free_target, {kDisc});
  EXPECT_EQ(aim.x, free_target.x);
  EXPECT_EQ(aim.y, free_target.y);
  DetourGuideOptions off;
  off.enabled = false;
  DetourGuide disabled(off);
  EXPECT_EQ(disabled.guide(Pose{0.0, 0.0, 0.1}, kTarget, {kDisc}).y, 0.0);
}

// The uncertainty margin puts a disc's circle through the robot whenever the
// robot stands inside the margin (uncertainty_margin.hpp). From a point on
// the circle, (0.5, 0) on kDisc's near side, a segment that leaves outwards
// or along the tangent does not enter the disc and blocks nothing; one that
// heads in enters at once. Counting the first as blocked sent every node's
// target 60 deg round the disc, to one side or the other from slot to slot,
// and the eight's robot stood and backed for 1.5 s at a static obstacle.
TEST(DetourGuide, ARobotOnTheCircleIsBlockedOnlyTowardsTheDisc) {
  const Pose on_circle{0.5, 0.0, 3.0};
  EXPECT_EQ(segmentEntryDistance(on_circle, Pose{0.0, -1.0, 0.0}, kDisc), std::numeric_limits<double>::infinity());
  EXPECT_EQ(segmentEntryDistance(on_circle, Pose{0.5, 1.0, 0.0}, kDisc), std::numeric_limits<double>::infinity());
  EXPECT_EQ(segmentEntryDistance(on_circle, kTarget, kDisc), 0.0);
  DetourGuide guide;
  const Pose away{0.2, -0.6, 0.0};
  const Pose aim = guide.guide(on_circle, away, {kDisc});
  EXPECT_EQ(aim.x, away.x);
  EXPECT_EQ(aim.y, away.y);
  EXPECT_NE(guide.guide(on_circle, kTarget, {kDisc}).y, 0.0);  // behind the disc: round it
}

// As a TargetShaper: the obstacle's disc is its radius plus the safety
// radius (0.3 + 0.2 = 0.5 as above), predicted at each node's time; a
// moving obstacle that has left the line by a node's time blocks nothing.
TEST(DetourGuide, ShapesEveryBlockedNodeAroundThePredictedDisc) {
  DetourGuide guide({}, 0.3);
  const std::vector<Obstacle> obstacles{{7, 1.0, 0.0, 1.5707963267948966, 1.0, 0.2}};  // moving up at 1 m/s
  const std::vector<int> offsets{0, 100};  // node 1 is 1 s ahead: the disc is at (1, 1) then
  const Pose robot{0.0, 0.0, 0.1};
  std::vector<Pose> targets{kTarget, kTarget};
  guide.shape(ShapingContext{0, 0.01, robot, obstacles, offsets}, targets);
  EXPECT_NEAR(targets[0].x, 0.5, 1e-12);
  EXPECT_NEAR(targets[0].y, std::sqrt(3.0) / 2, 1e-12);
  EXPECT_EQ(targets[1].x, kTarget.x);
  EXPECT_EQ(targets[1].y, kTarget.y);
}

}  // namespace
}  // namespace ugv
