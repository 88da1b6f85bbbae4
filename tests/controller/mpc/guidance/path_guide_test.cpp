// The path guide with a rollout whose answer is known (a fake, so the guide
// is tested alone): when it looks (only when wanted, then every
// check_every_slots), the window it cuts from the rollout, the path it
// puts on the node targets inside that window and nowhere else, and when it
// plans again (the estimate strays, an obstacle leaves its predicted track),
// the headings and inputs it hands the MPC inside the window, and its wait
// when the look-ahead ends mid-detour; and the planner thread's rule: a
// window asked for at slot k is adopted at k + latency_slots, never sooner
// (lock-step waits for it), late and counted in real time when it is not
// ready, and dropped when the obstacles it was planned for have moved.
#include <gtest/gtest.h>

#include <cmath>
#include <future>
#include <thread>

#include "common/angles.hpp"
#include "common/obstacle_motion.hpp"
#include "common/unicycle.hpp"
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
  PathGuide::RolloutSnapshotFn snapshot() {
    return [this] { return fn(); };
  }
};

// Latency 0: the window is adopted at the slot that looked (the tests of
// what the window is); the Latency tests below take the default.
PathGuideOptions enabled() {
  PathGuideOptions o;
  o.enabled = true;
  o.planner.latency_slots = 0;
  return o;
}

TEST(PathGuide, DisabledOrUnwantedItNeverLooks) {
  FakeRollout rollout;
  PathGuideOptions disabled;
  disabled.enabled = false;
  PathGuide off(disabled, kCircle, kTs, kSafetyRadius, InputLimits{});
  off.update(0, onCircle(0, 0.0), {}, true, rollout.snapshot());
  PathGuide unwanted(enabled(), kCircle, kTs, kSafetyRadius, InputLimits{});
  unwanted.update(0, onCircle(0, 0.0), {}, false, rollout.snapshot());
  EXPECT_EQ(rollout.calls, 0);
  EXPECT_FALSE(off.active());
  EXPECT_FALSE(unwanted.active());
}

TEST(PathGuide, OnItsReferenceAllTheWayItLooksAgainOnlyAfterCheckEverySlots) {
  FakeRollout rollout;
  rollout.bumped = false;
  PathGuide guide(enabled(), kCircle, kTs, kSafetyRadius, InputLimits{});
  const int every = PathGuideOptions{}.check_every_slots;
  for (Slot k = 0; k <= every; ++k) guide.update(k, onCircle(k, 0.0), {}, true, rollout.snapshot());
  EXPECT_EQ(rollout.calls, 2);  // at 0 and at check_every_slots
  EXPECT_FALSE(guide.active());
  EXPECT_EQ(guide.counts().adopted, 0);
}

TEST(PathGuide, CutsTheWindowFromTheRolloutAndShapesOnlyTheNodesInside) {
  FakeRollout rollout;
  PathGuide guide(enabled(), kCircle, kTs, kSafetyRadius, InputLimits{});
  guide.update(0, onCircle(0, 0.0), {}, true, rollout.snapshot());
  ASSERT_TRUE(guide.active());
  EXPECT_EQ(guide.counts().adopted, 1);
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
  // Inside the window the heading is the path's, turned to the nearest
  // multiple of 2 pi of the reference's (the targets stay unwrapped).
  EXPECT_NEAR(wrapAngle(targets[1].theta - guide.at(220)->theta), 0.0, 1e-12);
  EXPECT_LT(std::abs(targets[1].theta - kCircle.poseAt(2.2).theta), 3.141592653589793);
  EXPECT_EQ(targets[2].x, kCircle.poseAt(4.2).x);
  EXPECT_EQ(targets[2].theta, kCircle.poseAt(4.2).theta);
}

TEST(PathGuide, HandsTheMpcThePathsInputsOnlyForIntervalsWhollyInsideTheWindow) {
  FakeRollout rollout;
  PathGuideOptions ten_slot_blocks = enabled();
  ten_slot_blocks.window.block_slots = 10;
  PathGuide guide(ten_slot_blocks, kCircle, kTs, kSafetyRadius, InputLimits{});
  guide.update(0, onCircle(0, 0.0), {}, true, rollout.snapshot());
  ASSERT_TRUE(guide.active());
  // The window runs from slot 113 to 337 in blocks of block_slots (10) from
  // 113: from k = 123 the first interval is the block 123..133, the second
  // (133..333) lies inside too, the third (333..343) straddles the end.
  const std::vector<int> offsets{0, 10, 210, 220};
  const Input outside{0.123, 0.456};
  std::vector<Input> inputs(3, outside);
  const Pose robot = *guide.at(123);
  const std::vector<Obstacle> none;
  guide.feedForward(ShapingContext{123, kTs, robot, none, offsets}, inputs);
  // A block's input held for its 10 slots drives the path from 123 to 133.
  Pose s = *guide.at(123);
  for (int j = 0; j < 10; ++j) s = stepUnicycle(s, inputs[0], kTs);
  EXPECT_NEAR(s.x, guide.at(133)->x, 1e-12);
  EXPECT_NEAR(s.y, guide.at(133)->y, 1e-12);
  EXPECT_NEAR(s.theta, guide.at(133)->theta, 1e-12);
  EXPECT_NE(inputs[1].v, outside.v);
  EXPECT_EQ(inputs[2].v, outside.v);
  EXPECT_EQ(inputs[2].omega, outside.omega);

  PathGuideOptions positions_only = ten_slot_blocks;
  positions_only.feed_forward = false;
  PathGuide plain(positions_only, kCircle, kTs, kSafetyRadius, InputLimits{});
  plain.update(0, onCircle(0, 0.0), {}, true, rollout.snapshot());
  ASSERT_TRUE(plain.active());
  std::vector<Input> untouched(3, outside);
  plain.feedForward(ShapingContext{123, kTs, robot, none, offsets}, untouched);
  EXPECT_EQ(untouched[0].v, outside.v);
  std::vector<Pose> targets{kCircle.poseAt(1.23), kCircle.poseAt(1.33), kCircle.poseAt(3.33), kCircle.poseAt(3.43)};
  plain.shape(ShapingContext{123, kTs, robot, none, offsets}, targets);
  EXPECT_EQ(targets[1].theta, kCircle.poseAt(1.33).theta);  // positions only
  EXPECT_EQ(targets[1].x, plain.at(133)->x);
}

TEST(PathGuide, ALookAheadThatEndsMidDetourWaitsForTheWindowsStart) {
  // 2.5 s of look-ahead from slot 0 ends at 250, before the bump is back
  // (237) for trail_s (to 337): the window 113..337 is not cut at 250.
  PathGuideOptions options = enabled();
  options.look_ahead_s = 2.5;
  FakeRollout rollout;
  PathGuide guide(options, kCircle, kTs, kSafetyRadius, InputLimits{});
  for (Slot k = 0; k < 113; ++k) guide.update(k, onCircle(k, 0.0), {}, true, rollout.snapshot());
  EXPECT_EQ(rollout.calls, 1);
  EXPECT_FALSE(guide.active());
  // From the window's start the look-ahead reaches 363: the whole window.
  guide.update(113, onCircle(113, 0.0), {}, true, rollout.snapshot());
  EXPECT_EQ(rollout.calls, 2);
  ASSERT_TRUE(guide.active());
  EXPECT_TRUE(guide.at(113).has_value());
  EXPECT_TRUE(guide.at(337).has_value());
  EXPECT_FALSE(guide.at(338).has_value());
}

TEST(PathGuide, PlansAgainWhenTheEstimateStraysNotBefore) {
  FakeRollout rollout;
  PathGuide guide(enabled(), kCircle, kTs, kSafetyRadius, InputLimits{});
  guide.update(120, onCircle(120, 0.0), {}, true, rollout.snapshot());
  ASSERT_TRUE(guide.active());
  const double limit = PathGuideOptions{}.replan_deviation_m;
  const Pose on_path = *guide.at(121);
  guide.update(121, Pose{on_path.x + 0.9 * limit, on_path.y, on_path.theta}, {}, true, rollout.snapshot());
  EXPECT_EQ(rollout.calls, 1);
  const Pose later = *guide.at(122);
  guide.update(122, Pose{later.x + 1.1 * limit, later.y, later.theta}, {}, true, rollout.snapshot());
  EXPECT_EQ(rollout.calls, 2);
  EXPECT_TRUE(guide.active());
}

TEST(PathGuide, PlansAgainWhenAnObstacleLeavesItsPredictedTrack) {
  // A moving obstacle far from the circle (no disc near the path).
  const Obstacle far{4, 20.0, 20.0, 0.5, 0.5, 0.15};
  FakeRollout rollout;
  PathGuide guide(enabled(), kCircle, kTs, kSafetyRadius, InputLimits{});
  guide.update(120, onCircle(120, 0.0), {far}, true, rollout.snapshot());
  ASSERT_TRUE(guide.active());
  guide.update(121, *guide.at(121), {predictObstacle(far, kTs)}, true, rollout.snapshot());
  EXPECT_EQ(rollout.calls, 1);
  Obstacle swerved = predictObstacle(far, 2 * kTs);
  swerved.y += 0.1;
  guide.update(122, *guide.at(122), {swerved}, true, rollout.snapshot());
  EXPECT_EQ(rollout.calls, 2);
  Obstacle another = far;
  another.id = 5;
  guide.update(123, *guide.at(123), {predictObstacle(swerved, kTs), another}, true, rollout.snapshot());
  EXPECT_EQ(rollout.calls, 3);  // one appeared
}

// `rollout`, which each look runs only once `opened` is ready.
PathGuide::RolloutSnapshotFn heldUntil(FakeRollout& rollout, std::shared_future<void> opened) {
  return [&rollout, opened] {
    PathGuide::RolloutFn inner = rollout.fn();
    return PathGuide::RolloutFn([inner, opened](Slot k, const Pose& start, const std::vector<Obstacle>& obstacles,
                                                int slots, const PathGuide::EnoughFn& enough) {
      opened.wait();
      return inner(k, start, obstacles, slots, enough);
    });
  };
}

TEST(PathGuideLatency, AWindowIsAdoptedExactlyLatencySlotsAfterTheLookNeverSooner) {
  FakeRollout rollout;
  PathGuideOptions options = enabled();
  options.planner.latency_slots = 40;
  PathGuide guide(options, kCircle, kTs, kSafetyRadius, InputLimits{});
  guide.update(0, onCircle(0, 0.0), {}, true, rollout.snapshot());
  EXPECT_EQ(guide.slotEvents(), kGuideAsked);
  for (Slot k = 1; k < 40; ++k) {
    guide.update(k, onCircle(k, 0.0), {}, true, rollout.snapshot());
    EXPECT_FALSE(guide.active()) << "slot " << k;
    EXPECT_EQ(guide.slotEvents(), 0) << "slot " << k;
  }
  guide.update(40, onCircle(40, 0.0), {}, true, rollout.snapshot());
  ASSERT_TRUE(guide.active());
  EXPECT_EQ(guide.slotEvents(), kGuideAdopted);
  EXPECT_GT(guide.slotWorkMs(), 0.0);
  EXPECT_EQ(rollout.calls, 1);
  EXPECT_EQ(guide.counts().asked, 1);
  EXPECT_EQ(guide.counts().adopted, 1);
  EXPECT_EQ(guide.counts().adopted_late, 0);
  // The same window as with latency 0 (it starts at 113, after slot 40).
  PathGuide at_once(enabled(), kCircle, kTs, kSafetyRadius, InputLimits{});
  at_once.update(0, onCircle(0, 0.0), {}, true, rollout.snapshot());
  for (Slot j = 100; j < 340; ++j) {
    ASSERT_EQ(guide.at(j).has_value(), at_once.at(j).has_value()) << j;
    if (guide.at(j)) {
      EXPECT_EQ(guide.at(j)->x, at_once.at(j)->x) << j;
    }
  }
}

// A lock-step guide with `latency` on the circle from slot 0 until the
// first look is due.
PathGuide runOnCircleUntilDue(FakeRollout& rollout, int latency) {
  PathGuideOptions options = enabled();
  options.planner.latency_slots = latency;
  PathGuide guide(options, kCircle, kTs, kSafetyRadius, InputLimits{});
  for (Slot k = 0; k <= latency; ++k) guide.update(k, onCircle(k, 0.0), {}, true, rollout.snapshot());
  return guide;
}

TEST(PathGuideLatency, AWindowStartsNoSoonerThanTheSlotThatAdoptsIt) {
  // The rollout leaves at 163; with lead_s the window would start at 113,
  // before slot 130 adopts it: it starts there.
  FakeRollout rollout;
  const PathGuide guide = runOnCircleUntilDue(rollout, 130);
  ASSERT_TRUE(guide.active());
  EXPECT_FALSE(guide.at(129).has_value());
  EXPECT_EQ(guide.at(130)->x, onCircle(130, 0.0).x);  // from the rollout's state there
  EXPECT_TRUE(guide.at(337).has_value());
}

TEST(PathGuideLatency, AWindowCutToLessThanTwoBlocksByItsAdoptionSlotIsNotPlanned) {
  // The window 113..337 cut at slot 330: 7 slots, under two 10-slot blocks
  // (2 variables for the end state's 3 equalities).
  FakeRollout rollout;
  const PathGuide guide = runOnCircleUntilDue(rollout, 330);
  EXPECT_FALSE(guide.active());
  EXPECT_EQ(guide.counts().asked, 2);  // the second at 330: the next check (50) is past
  EXPECT_EQ(guide.counts().adopted + guide.counts().infeasible + guide.counts().dropped, 0);
}

TEST(PathGuideLatency, AWindowPlannedForObstaclesThatHaveSinceMovedIsDropped) {
  const Obstacle far{4, 20.0, 20.0, 0.5, 0.5, 0.15};
  FakeRollout rollout;
  PathGuideOptions options = enabled();
  options.planner.latency_slots = 10;
  PathGuide guide(options, kCircle, kTs, kSafetyRadius, InputLimits{});
  guide.update(0, onCircle(0, 0.0), {far}, true, rollout.snapshot());
  for (Slot k = 1; k < 10; ++k) guide.update(k, onCircle(k, 0.0), {predictObstacle(far, k * kTs)}, true, rollout.snapshot());
  Obstacle swerved = predictObstacle(far, 10 * kTs);
  swerved.x += 0.1;
  guide.update(10, onCircle(10, 0.0), {swerved}, true, rollout.snapshot());
  EXPECT_FALSE(guide.active());
  // Dropped, and a new look asked for at once, from the obstacles as they are now.
  EXPECT_EQ(guide.slotEvents(), kGuideDropped | kGuideAsked);
  EXPECT_EQ(guide.counts().dropped, 1);
  EXPECT_EQ(guide.counts().adopted, 0);
  EXPECT_EQ(guide.counts().asked, 2);
  for (Slot k = 11; k <= 20; ++k) {
    guide.update(k, onCircle(k, 0.0), {predictObstacle(swerved, (k - 10) * kTs)}, true, rollout.snapshot());
  }
  EXPECT_TRUE(guide.active());
  EXPECT_EQ(guide.counts().adopted, 1);
}

TEST(PathGuideLatency, RealTimeAdoptsAWindowNotReadyAtItsSlotAtTheFirstSlotItIsAndCountsItLate) {
  FakeRollout rollout;
  std::promise<void> open;
  const PathGuide::RolloutSnapshotFn held = heldUntil(rollout, open.get_future().share());
  PathGuideOptions options = enabled();
  options.planner = PlannerThreadOptions{5, false};
  PathGuide guide(options, kCircle, kTs, kSafetyRadius, InputLimits{});
  for (Slot k = 0; k <= 8; ++k) {
    guide.update(k, onCircle(k, 0.0), {}, true, held);
    EXPECT_FALSE(guide.active()) << "slot " << k;
  }
  open.set_value();
  // The look finishes on its thread; the first slot that finds it ready adopts it.
  while (!guide.lookReady()) std::this_thread::yield();
  guide.update(9, onCircle(9, 0.0), {}, true, held);
  ASSERT_TRUE(guide.active());
  EXPECT_EQ(guide.slotEvents(), kGuideAdopted | kGuideLate);
  EXPECT_EQ(guide.counts().adopted, 1);
  EXPECT_EQ(guide.counts().adopted_late, 1);
  EXPECT_EQ(guide.counts().late, 1);
}

TEST(PathGuideLatency, ALateLookThatHoldsNoWindowIsCountedLateToo) {
  // On its reference all the way: the look holds nothing, but taking it late
  // moves the next look, so it counts.
  FakeRollout rollout;
  rollout.bumped = false;
  std::promise<void> open;
  const PathGuide::RolloutSnapshotFn held = heldUntil(rollout, open.get_future().share());
  PathGuideOptions options = enabled();
  options.planner = PlannerThreadOptions{5, false};
  PathGuide guide(options, kCircle, kTs, kSafetyRadius, InputLimits{});
  for (Slot k = 0; k <= 6; ++k) guide.update(k, onCircle(k, 0.0), {}, true, held);
  open.set_value();
  while (!guide.lookReady()) std::this_thread::yield();
  guide.update(7, onCircle(7, 0.0), {}, true, held);
  EXPECT_EQ(guide.slotEvents(), kGuideLate);
  EXPECT_EQ(guide.counts().late, 1);
  EXPECT_EQ(guide.counts().adopted_late, 0);
}

}  // namespace
}  // namespace ugv
