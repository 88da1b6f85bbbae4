// Warm starts by hand: the shifted plan on the grid, the advanced shift, the
// candidate list and the preference for the shifted plan.
#include <gtest/gtest.h>

#include "controller/mpc/warm_start.hpp"

namespace ugv {
namespace {

// Slot j of the previous plan has v = j / 10, so every element tells its slot.
std::vector<Input> numbered(int slots) {
  std::vector<Input> inputs;
  for (int j = 0; j < slots; ++j) inputs.push_back(Input{0.1 * j, 0.0});
  return inputs;
}

MpcProblemData restingProblem() {
  MpcProblemData data;
  data.interval_slots = {2, 2, 4};
  data.reference_states.assign(4, Pose{1.0, 0.0, 0.0});
  data.reference_inputs.assign(3, Input{});
  return data;
}

// restingProblem at 0.1 s slots, where 2 cm more or less of position counts.
MpcProblemData tenthSecondProblem() {
  MpcProblemData data = restingProblem();
  data.ts_s = 0.1;
  return data;
}

// An 8-slot previous plan: `first` over the first interval (2 slots), then
// `rest`.
std::vector<Input> firstIntervalThen(const Input& first, const Input& rest) {
  std::vector<Input> inputs(8, rest);
  inputs[0] = inputs[1] = first;
  return inputs;
}

TEST(WarmStart, ShiftsThePreviousPlanBySlotOntoTheGrid) {
  // Intervals of 2, 2, 4 slots start at slots 0, 2, 4 from k: the old plan's
  // slots 1, 3 and 5.
  const std::vector<Input> shifted = shiftedIntervalInputs(numbered(8), {2, 2, 4});
  ASSERT_EQ(shifted.size(), 3u);
  EXPECT_DOUBLE_EQ(shifted[0].v, 0.1);
  EXPECT_DOUBLE_EQ(shifted[1].v, 0.3);
  EXPECT_DOUBLE_EQ(shifted[2].v, 0.5);
  EXPECT_TRUE(shiftedIntervalInputs({}, {2, 2, 4}).empty());
  const std::vector<Input> slots = shiftedSlotInputs(numbered(3), 3);
  ASSERT_EQ(slots.size(), 3u);
  EXPECT_DOUBLE_EQ(slots[0].v, 0.1);
  EXPECT_DOUBLE_EQ(slots[1].v, 0.2);
  EXPECT_DOUBLE_EQ(slots[2].v, 0.0);  // ends stopped
  EXPECT_EQ(shiftedSlotInputs({}, 4).size(), 4u);
}

TEST(WarmStart, ShiftsBySeveralSlotsAndHoldsTheLastBeyondTheEnd) {
  // Shifted by the first interval (2 slots): the old plan's slots 2, 4, 6.
  const std::vector<Input> advanced = shiftedIntervalInputs(numbered(8), {2, 2, 4}, 2);
  ASSERT_EQ(advanced.size(), 3u);
  EXPECT_DOUBLE_EQ(advanced[0].v, 0.2);
  EXPECT_DOUBLE_EQ(advanced[1].v, 0.4);
  EXPECT_DOUBLE_EQ(advanced[2].v, 0.6);
  // Past the end the previous plan's last slot stands in.
  EXPECT_DOUBLE_EQ(shiftedIntervalInputs(numbered(5), {2, 2, 4}, 2)[2].v, 0.4);
}

// A plan that waits its first interval (2 slots) and then drives to the goal
// 1 m ahead: shifted by one slot it waits a whole interval again, advanced
// past the wait it drives at once and scores lower, so it stands for the
// shifted plan; switched off, the one-slot shift is kept.
TEST(WarmStart, AWaitingPlanIsAdvancedPastItsFirstInterval) {
  const MpcProblem problem(tenthSecondProblem());
  const std::vector<Input> wait_then_drive = firstIntervalThen(Input{0.0, 0.0}, Input{0.5, 0.0});
  WarmStartOptions options;
  const std::vector<Input> advanced = shiftedPlan(problem, wait_then_drive, options).inputs;
  ASSERT_EQ(advanced.size(), 3u);
  EXPECT_DOUBLE_EQ(advanced[0].v, 0.5);
  options.advanced_plan = false;
  EXPECT_DOUBLE_EQ(shiftedPlan(problem, wait_then_drive, options).inputs[0].v, 0.0);
  EXPECT_TRUE(shiftedPlan(problem, {}, WarmStartOptions{}).inputs.empty());
}

// The same waiting plan beside an obstacle that driving at once would graze
// (1 mm inside its disc at the first node, a penalty far below what the
// earlier start gains): the one-slot shift is kept, since SQP from inside a
// disc can find its linearised constraints inconsistent.
TEST(WarmStart, TheAdvancedPlanGoesNoDeeperIntoAnObstacle) {
  MpcProblemData data = tenthSecondProblem();
  NodeObstacleConstraint grazed;
  grazed.node = 1;
  grazed.x = 0.15;  // the advanced plan is at x = 0.1 at node 1, the shifted one at 0
  grazed.min_distance = 0.051;
  data.obstacles.push_back(grazed);
  const MpcProblem problem(data);
  const std::vector<Input> wait_then_drive = firstIntervalThen(Input{0.0, 0.0}, Input{0.5, 0.0});
  const std::vector<Input> kept = shiftedPlan(problem, wait_then_drive, WarmStartOptions{}).inputs;
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_DOUBLE_EQ(kept[0].v, 0.0);
  EXPECT_LT(scoreRollout(problem, problem.rollout(shiftedIntervalInputs(wait_then_drive, {2, 2, 4}, 2)),
                         CandidateScoring{}),
            scoreRollout(problem, problem.rollout(kept), CandidateScoring{}));  // it would score better
}

// Where the previous plan's first interval does the work (drive the 0.1 m to
// the goal, then stand), skipping it would stand 0.1 m short: the one-slot
// shift stays.
TEST(WarmStart, APlanWhoseFirstIntervalCountsKeepsTheOneSlotShift) {
  MpcProblemData data = tenthSecondProblem();
  data.reference_states.assign(4, Pose{0.1, 0.0, 0.0});
  const MpcProblem problem(data);
  const std::vector<Input> drive_then_stand = firstIntervalThen(Input{0.5, 0.0}, Input{0.0, 0.0});
  const std::vector<Input> kept = shiftedPlan(problem, drive_then_stand, WarmStartOptions{}).inputs;
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_DOUBLE_EQ(kept[0].v, 0.5);
  EXPECT_DOUBLE_EQ(kept[1].v, 0.0);
}

TEST(WarmStart, CandidatesAreShiftedFeedForwardThenPrimitivesWithinTheLimits) {
  const MpcProblemData data = restingProblem();
  const std::vector<Input> shifted(3, Input{0.2, 0.0});
  // Shifted plan, feed-forward, face-and-drive both ways, 3 speeds x 5 turns.
  const auto all = candidateInputs(data, shifted, true);
  EXPECT_EQ(all.size(), 1u + 1u + 2u + 15u);
  EXPECT_EQ(candidateInputs(data, shifted, false).size(), 2u);
  EXPECT_EQ(candidateInputs(data, {}, false).size(), 1u);
  for (const auto& candidate : all) {
    ASSERT_EQ(candidate.size(), 3u);
    for (const Input& u : candidate) EXPECT_TRUE(data.limits.admits(u));
  }
}

TEST(WarmStart, TheShiftedPlanWinsUnlessAnotherIsClearlyBetter) {
  const MpcProblem problem(tenthSecondProblem());
  // The goal is 1 m ahead: backing off 1.6 cm costs a few per cent more
  // than standing still (the feed-forward), but the shifted plan keeps its
  // place while it scores within 20 % of the best; backing off at full
  // speed does not.
  const std::vector<Input> creep_back(3, Input{-0.02, 0.0});
  const BestCandidate kept = bestCandidate(problem, rolledOut(problem, creep_back), false, CandidateScoring{});
  EXPECT_TRUE(kept.is_shifted_plan);
  EXPECT_TRUE(kept.scored);
  const std::vector<Input> backwards(3, Input{-1.0, 0.0});
  const BestCandidate replaced = bestCandidate(problem, rolledOut(problem, backwards), false, CandidateScoring{});
  EXPECT_FALSE(replaced.is_shifted_plan);
  EXPECT_DOUBLE_EQ(replaced.z[MpcProblem::inputOffset(0)], 0.0);  // the feed-forward
}

}  // namespace
}  // namespace ugv
