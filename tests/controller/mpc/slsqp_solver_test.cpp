// The solver stage: bounds from the problem's limits, acceptance, the
// polish pass (its ablation: without it a loosely stopped solve stays
// unaccepted), and its caps: an evaluation cap that returns the best iterate
// seen, and a deadline shared by both passes (tested with one already past,
// so no test depends on how fast the machine is).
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
  loose.formulation = SlsqpFormulation::kMultipleShooting;  // condensed has no dynamics defect to close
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

// A start that satisfies every constraint: the rollout of standing still
// keeps the robot at the origin, 0.15 m from the obstacle's centre (0.1 m
// required).
std::vector<double> feasibleStart(const MpcProblem& problem) {
  return problem.rollout(std::vector<Input>(3, Input{}));
}

TEST(SlsqpSolver, AtTheEvaluationCapTheResultIsFeasibleAndNoDearerThanAFeasibleStart) {
  const MpcProblem problem(farGoal());
  const std::vector<double> z0 = feasibleStart(problem);
  ASSERT_EQ(problem.maxViolation(z0.data()), 0.0);
  const double start_cost = problem.cost(z0.data(), nullptr);
  SlsqpOptions options;
  options.polish = false;
  const int uncapped = solveSlsqp(problem, z0, options).evaluations;
  ASSERT_GE(uncapped, 4);  // the caps below stop it short
  for (int cap = 1; cap < uncapped; ++cap) {
    options.max_evaluations = cap;
    const SlsqpResult r = solveSlsqp(problem, z0, options);
    ASSERT_EQ(r.status, SlsqpStatus::kEvaluationCap) << cap;
    EXPECT_EQ(r.evaluations, cap);
    // SQP's iterates leave the feasible set on the way (the dynamics are
    // linearised); whatever the last one was, the answer is feasible and no
    // dearer than the feasible start.
    EXPECT_TRUE(r.accepted) << cap;
    EXPECT_LE(r.cost, start_cost) << cap;
    EXPECT_EQ(r.cost, problem.cost(r.z.data(), nullptr)) << cap;
    const SlsqpResult again = solveSlsqp(problem, z0, options);
    EXPECT_EQ(again.z, r.z) << cap;  // the cap is deterministic: same work, same answer
  }
}

TEST(SlsqpSolver, ADeadlineAlreadyPastRunsNeitherPass) {
  const MpcProblem problem(farGoal());
  const Deadline past = Deadline::at(Deadline::Clock::time_point{});
  // A feasible start is the answer as it is, and accepted.
  const std::vector<double> z0 = feasibleStart(problem);
  const SlsqpResult r = solveSlsqp(problem, z0, SlsqpOptions{}, past);
  EXPECT_EQ(r.status, SlsqpStatus::kTimeCap);
  EXPECT_EQ(r.evaluations, 0);
  EXPECT_FALSE(r.polished);
  EXPECT_EQ(r.z, z0);
  EXPECT_TRUE(r.accepted);
  // An infeasible one (the polish test's start, which a second pass would
  // otherwise fix) stays unaccepted: the polish pass gets no budget of its own.
  std::vector<double> broken(problem.numVariables(), 0.0);
  for (int i = 0; i < 3; ++i) broken[MpcProblem::inputOffset(i)] = 1.0;
  const SlsqpResult unfixed = solveSlsqp(problem, broken, SlsqpOptions{}, past);
  EXPECT_EQ(unfixed.evaluations, 0);
  EXPECT_FALSE(unfixed.accepted);
}

TEST(Deadline, TheEarlierOfTwoHoldsAndOneUnsetGivesWay) {
  const Deadline passed = Deadline::within(-1.0);  // a slot's point already behind
  ASSERT_TRUE(passed.isSet());
  EXPECT_LE(passed.remainingMs(), -1.0);
  const Deadline later = Deadline::within(1e6);
  EXPECT_LE(Deadline::earliest(passed, later).remainingMs(), 0.0);
  EXPECT_LE(Deadline::earliest(later, passed).remainingMs(), 0.0);
  EXPECT_GT(Deadline::earliest(Deadline(), later).remainingMs(), 1e5);
  EXPECT_GT(Deadline::earliest(later, Deadline()).remainingMs(), 1e5);
  EXPECT_FALSE(Deadline::earliest(Deadline(), Deadline()).isSet());
}

TEST(SlsqpSolver, NoDeadlineIsTheDeterministicSolve) {
  // max_time_ms = 0 (lock-step) makes no deadline, and an unset one changes
  // nothing against the evaluation cap alone.
  const MpcProblem problem(farGoal());
  const std::vector<double> z0 = feasibleStart(problem);
  EXPECT_FALSE(Deadline::in(0.0).isSet());
  const SlsqpResult by_options = solveSlsqp(problem, z0, SlsqpOptions{});
  const SlsqpResult unset = solveSlsqp(problem, z0, SlsqpOptions{}, Deadline());
  EXPECT_EQ(by_options.z, unset.z);
  EXPECT_EQ(by_options.evaluations, unset.evaluations);
}

}  // namespace
}  // namespace ugv
