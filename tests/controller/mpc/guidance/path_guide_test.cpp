// The path guide with a rollout whose answer is known (a fake, so the guide
// is tested alone): when it looks (only when wanted, then every
// check_every_slots), the window it cuts from the rollout, the path it
// puts on the node targets inside that window and nowhere else, and when it
// plans again (the estimate strays, an obstacle leaves its predicted track).
#include <gtest/gtest.h>

#include <cmath>

#include "common/obstacle_motion.hpp"
#include "controller/mpc/guidance/path_guide.hpp"

namespace ugv {
namespace {

constexpr double kTs = 0.01;
constexpr double kSafetyRadius = 0.54;
const ReferenceTrajectory kCircle({ReferenceKind::kCircle, 5.0, 50.0, {}});

// Radial offset (m) of the fake rollout from the circle at absolute slot j:
// a smooth 0.2 m bump over slots 150..250, zero elsewhere.
double bump(Slot j) {
  if (j <= 150 || j >= 250) return 0.0;
  return 0.2 * std::pow(std::sin(3.141592653589793 * static_cast<double>(j - 150) / 100.0), 2);
}

Pose onCircle(Slot j, double offset) {
  const Pose r = kCircle.poseAt(static_cast<double>(j) * kTs);
  const double scale = (5.0 + offset) / 5.0;
  return Pose{r.x * scale, r.y * scale, r.theta};
}

struct FakeRollout {
  bool bumped = true;
  int calls = 0;

  PathGuide::RolloutFn fn() {
    return [this](Slot k, const Pose&, const std::vector<Obstacle>&, int slots, const PathGuide::EnoughFn& enough) {
      ++calls;
      Rollout r;
      for (int j = 0; j < slots; ++j) {
        r.states.push_back(onCircle(k + j + 1, bumped ? bump(k + j + 1) : 0.0));
        r.inputs.push_back(kCircle.inputAt(static_cast<double>(k + j) * kTs));
        if (enough(j, r.states.back())) break;
      }
      return r;
    };
  }
};

PathGuideOptions enabled() {
  PathGuideOptions o;
  o.enabled = true;
  return o;
}

TEST(PathGuide, DisabledOrUnwantedItNeverLooks) {
  FakeRollout rollout;
  PathGuideOptions disabled;
  disabled.enabled = false;
  PathGuide off(disabled, kCircle, kTs, kSafetyRadius, InputLimits{});
  off.update(0, onCircle(0, 0.0), {}, true, rollout.fn());
  PathGuide unwanted(enabled(), kCircle, kTs, kSafetyRadius, InputLimits{});
  unwanted.update(0, onCircle(0, 0.0), {}, false, rollout.fn());
  EXPECT_EQ(rollout.calls, 0);
  EXPECT_FALSE(off.active());
  EXPECT_FALSE(unwanted.active());
}

TEST(PathGuide, OnItsReferenceAllTheWayItLooksAgainOnlyAfterCheckEverySlots) {
  FakeRollout rollout;
  rollout.bumped = false;
  PathGuide guide(enabled(), kCircle, kTs, kSafetyRadius, InputLimits{});
  const int every = PathGuideOptions{}.check_every_slots;
  for (Slot k = 0; k <= every; ++k) guide.update(k, onCircle(k, 0.0), {}, true, rollout.fn());
  EXPECT_EQ(rollout.calls, 2);  // at 0 and at check_every_slots
  EXPECT_FALSE(guide.active());
  EXPECT_EQ(guide.planned(), 0);
}

TEST(PathGuide, CutsTheWindowFromTheRolloutAndShapesOnlyTheNodesInside) {
  FakeRollout rollout;
  PathGuide guide(enabled(), kCircle, kTs, kSafetyRadius, InputLimits{});
  guide.update(0, onCircle(0, 0.0), {}, true, rollout.fn());
  ASSERT_TRUE(guide.active());
  EXPECT_EQ(guide.planned(), 1);
  // The bump passes off_reference_m (3 cm) after slot 150 + 100 asin(sqrt(0.15)) / pi
  // = 162.7 and is last above it at 237; the window is lead_s (50 slots)
  // before and trail_s (100 slots) after.
  const Slot leaves = 163, back = 237;
  EXPECT_FALSE(guide.at(leaves - 51).has_value());
  ASSERT_TRUE(guide.at(leaves - 50).has_value());
  ASSERT_TRUE(guide.at(back + 100).has_value());
  EXPECT_FALSE(guide.at(back + 101).has_value());
  // With nothing in the way the optimised path keeps far nearer the circle
  // than the rollout's 0.2 m at the bump's top.
  const Pose top = *guide.at(200);
  const Pose reference = kCircle.poseAt(200 * kTs);
  EXPECT_LT(std::hypot(top.x - reference.x, top.y - reference.y), 0.05);

  // Nodes at slots 120, 220, 420 from k = 120: the first two in the window.
  const std::vector<int> offsets{0, 100, 300};
  std::vector<Pose> targets{kCircle.poseAt(1.2), kCircle.poseAt(2.2), kCircle.poseAt(4.2)};
  const Pose robot = *guide.at(120);
  const std::vector<Obstacle> none;
  const ShapingContext context{120, kTs, robot, none, offsets};
  guide.shape(context, targets);
  EXPECT_EQ(targets[0].x, guide.at(120)->x);
  EXPECT_EQ(targets[1].y, guide.at(220)->y);
  EXPECT_EQ(targets[1].theta, kCircle.poseAt(2.2).theta);  // headings are never moved
  EXPECT_EQ(targets[2].x, kCircle.poseAt(4.2).x);
}

TEST(PathGuide, PlansAgainWhenTheEstimateStraysNotBefore) {
  FakeRollout rollout;
  PathGuide guide(enabled(), kCircle, kTs, kSafetyRadius, InputLimits{});
  guide.update(120, onCircle(120, 0.0), {}, true, rollout.fn());
  ASSERT_TRUE(guide.active());
  const double limit = PathGuideOptions{}.replan_deviation_m;
  const Pose on_path = *guide.at(121);
  guide.update(121, Pose{on_path.x + 0.9 * limit, on_path.y, on_path.theta}, {}, true, rollout.fn());
  EXPECT_EQ(rollout.calls, 1);
  const Pose later = *guide.at(122);
  guide.update(122, Pose{later.x + 1.1 * limit, later.y, later.theta}, {}, true, rollout.fn());
  EXPECT_EQ(rollout.calls, 2);
  EXPECT_TRUE(guide.active());
}

TEST(PathGuide, PlansAgainWhenAnObstacleLeavesItsPredictedTrack) {
  // A moving obstacle far from the circle (no disc near the path).
  const Obstacle far{4, 20.0, 20.0, 0.5, 0.5, 0.15};
  FakeRollout rollout;
  PathGuide guide(enabled(), kCircle, kTs, kSafetyRadius, InputLimits{});
  guide.update(120, onCircle(120, 0.0), {far}, true, rollout.fn());
  ASSERT_TRUE(guide.active());
  guide.update(121, *guide.at(121), {predictObstacle(far, kTs)}, true, rollout.fn());
  EXPECT_EQ(rollout.calls, 1);
  Obstacle swerved = predictObstacle(far, 2 * kTs);
  swerved.y += 0.1;
  guide.update(122, *guide.at(122), {swerved}, true, rollout.fn());
  EXPECT_EQ(rollout.calls, 2);
  Obstacle another = far;
  another.id = 5;
  guide.update(123, *guide.at(123), {predictObstacle(swerved, kTs), another}, true, rollout.fn());
  EXPECT_EQ(rollout.calls, 3);  // one appeared
}

}  // namespace
}  // namespace ugv
