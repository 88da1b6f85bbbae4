// Plan selection: an accepted solve as it is, expanded to slots; a failed
// one from the fallback pool, and (the pool's ablation) what the fallback
// is without the pool's primitives.
#include <gtest/gtest.h>

#include <cmath>

#include "common/unicycle.hpp"
#include "controller/mpc/plan_selection.hpp"

namespace ugv {
namespace {

// Robot at the origin facing +x, previous plan driving on at 1 m/s, and an
// obstacle now reported 0.35 m ahead (inflated disc 0.69 m): the shifted
// plan drives into it; backing away is in the pool.
MpcProblemData blockedProblem() {
  MpcProblemData data;
  data.interval_slots = {5, 5, 10};
  data.reference_states.assign(4, Pose{1.0, 0.0, 0.0});
  data.reference_inputs.assign(3, Input{});
  for (int node = 1; node <= 3; ++node) data.obstacles.push_back({node, 0.35, 0.0, 0.69});
  return data;
}

SlsqpResult failed() {
  SlsqpResult r;
  r.status = SlsqpStatus::kFailed;
  r.max_violation = HUGE_VAL;
  return r;
}

double depthAtTheEnd(const std::vector<Input>& slots) {
  Pose s;
  for (const Input& u : slots) s = stepUnicycle(s, u, 0.01);
  return 0.69 - std::hypot(s.x - 0.35, s.y);
}

TEST(PlanSelection, AnAcceptedSolveIsSentExpandedToSlots) {
  const MpcProblem problem(blockedProblem());
  SlsqpResult solved;
  solved.status = SlsqpStatus::kEvaluationCap;
  solved.accepted = true;
  solved.cost = 3.5;
  solved.z.assign(problem.numVariables(), 0.0);
  for (int i = 0; i < 3; ++i) solved.z[MpcProblem::inputOffset(i)] = -0.1 * (i + 1);
  const SelectedPlan plan = selectPlan(problem, solved, {}, FallbackOptions{});
  EXPECT_EQ(plan.status, MpcStatus::kAcceptedAtCap);
  EXPECT_FALSE(plan.fallback());
  EXPECT_EQ(plan.cost, 3.5);
  ASSERT_EQ(plan.slot_inputs.size(), 20u);
  EXPECT_DOUBLE_EQ(plan.slot_inputs[4].v, -0.1);
  EXPECT_DOUBLE_EQ(plan.slot_inputs[5].v, -0.2);
  EXPECT_DOUBLE_EQ(plan.slot_inputs[19].v, -0.3);
}

TEST(PlanSelection, AFailedSolveBacksAwayWithThePoolAndDrivesOnWithoutIt) {
  const MpcProblem problem(blockedProblem());
  const std::vector<Input> previous(21, Input{1.0, 0.0});
  const SelectedPlan with_pool = selectPlan(problem, failed(), previous, FallbackOptions{});
  EXPECT_EQ(with_pool.status, MpcStatus::kFallbackWarmStart);
  EXPECT_TRUE(with_pool.fallback());
  // The primitive that backs straight off at half speed: 0.1 m in 0.2 s,
  // 0.69 - 0.45 = 0.24 m deep at the end and on its way out.
  EXPECT_DOUBLE_EQ(with_pool.slot_inputs.front().v, -0.5);
  EXPECT_NEAR(depthAtTheEnd(with_pool.slot_inputs), 0.24, 1e-9);

  FallbackOptions no_primitives;
  no_primitives.motion_primitives = false;
  const SelectedPlan without_pool = selectPlan(problem, failed(), previous, no_primitives);
  // The pool is then the shifted plan (0.54 m deep after 0.2 s) and the
  // feed-forward, standing still: 0.69 - 0.35 = 0.34 m deep, for ever.
  EXPECT_NEAR(depthAtTheEnd(without_pool.slot_inputs), 0.34, 1e-12);
}

TEST(PlanSelection, WithNothingToFallBackOnItStops) {
  MpcProblemData data = blockedProblem();
  data.initial.x = std::nan("");
  const MpcProblem problem(data);
  const SelectedPlan plan = selectPlan(problem, failed(), {}, FallbackOptions{});
  EXPECT_EQ(plan.status, MpcStatus::kFallbackStop);
  ASSERT_EQ(plan.slot_inputs.size(), 20u);
  for (const Input& u : plan.slot_inputs) EXPECT_EQ(u.v, 0.0);
}

}  // namespace
}  // namespace ugv
