// The solver stage: bounds from the problem's limits, acceptance, and the
// polish pass (its ablation: without it a loosely stopped solve stays
// unaccepted).
#include <gtest/gtest.h>

#include "controller/mpc/slsqp_solver.hpp"

namespace ugv {
namespace {

// Drive from the origin to (1, 0.5) within 0.2 s: the bounds, not the goal,
// decide, and 1 m/s, 140 deg/s are active.
MpcProblemData farGoal() {
  MpcProblemData data;
  data.interval_slots = {5, 5, 10};
  data.reference_states.assign(4, Pose{1.0, 0.5, 0.0});
  data.reference_inputs.assign(3, Input{});
  data.obstacles.push_back({3, 0.15, 0.0, 0.1});  // across the straight way
  return data;
}

TEST(SlsqpSolver, KeepsTheInputsWithinTheProblemsLimits) {
  MpcProblemData data = farGoal();
  data.limits = InputLimits{0.5, 1.0};
  const MpcProblem problem(data);
  const SlsqpResult r = solveSlsqp(problem, problem.rollout(std::vector<Input>(3, Input{2.0, 3.0})), SlsqpOptions{});
  ASSERT_NE(r.status, SlsqpStatus::kFailed);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(data.limits.admits(Input{r.z[MpcProblem::inputOffset(i)], r.z[MpcProblem::inputOffset(i) + 1]}));
  }
}

TEST(SlsqpSolver, PolishClosesTheGapALooseStopLeaves) {
  const MpcProblem problem(farGoal());
  // Inputs at full speed but every node state left at the origin: the
  // dynamics are violated by up to 0.2 m at the start.
  std::vector<double> z0(problem.numVariables(), 0.0);
  for (int i = 0; i < 3; ++i) z0[MpcProblem::inputOffset(i)] = 1.0;
  SlsqpOptions loose;
  loose.relative_tolerance = 0.1;  // stops after a step or two
  loose.acceptance_tolerance = 1e-4;
  loose.polish = false;
  const SlsqpResult unpolished = solveSlsqp(problem, z0, loose);
  ASSERT_EQ(unpolished.status, SlsqpStatus::kConverged);
  EXPECT_FALSE(unpolished.polished);
  EXPECT_GT(unpolished.max_violation, loose.acceptance_tolerance);
  EXPECT_FALSE(unpolished.accepted);

  loose.polish = true;
  const SlsqpResult polished = solveSlsqp(problem, z0, loose);
  EXPECT_TRUE(polished.polished);
  EXPECT_TRUE(polished.accepted);
  EXPECT_GT(polished.evaluations, unpolished.evaluations);
  EXPECT_LE(polished.evaluations, loose.max_evaluations);  // one cap for both passes
}

}  // namespace
}  // namespace ugv
