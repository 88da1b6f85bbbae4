// The condensed problem: its values are the multiple-shooting problem's at
// the rolled-out point, its adjoint gradient and its obstacle Jacobian match
// central finite differences, and SLSQP reaches the same optimum through it
// as through multiple shooting.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "controller/mpc/condensed_problem.hpp"
#include "controller/mpc/slsqp_solver.hpp"
#include "tests/controller/mpc/random_problem.hpp"

namespace ugv {
namespace {
using testing_support::expectJacobianMatchesCentralDifferences;
using testing_support::randomPoint;
using testing_support::randomProblem;

std::vector<Input> inputsOfPoint(const std::vector<double>& w) {
  std::vector<Input> inputs;
  for (size_t i = 0; i + 1 < w.size(); i += 2) inputs.push_back({w[i], w[i + 1]});
  return inputs;
}

TEST(CondensedProblem, ExpandsToTheRolloutAndEvaluatesThere) {
  std::mt19937_64 rng(11);
  const MpcProblem problem(randomProblem(rng, 6, 10));
  CondensedProblem condensed(problem);
  ASSERT_EQ(condensed.numVariables(), 12);
  const std::vector<double> w = randomPoint(rng, condensed.numVariables());
  const std::vector<double> z = problem.rollout(inputsOfPoint(w));
  EXPECT_EQ(condensed.expand(w.data()), z);
  EXPECT_EQ(condensed.inputsOf(z), w);
  EXPECT_EQ(condensed.cost(w.data(), nullptr), problem.cost(z.data(), nullptr));
  std::vector<double> g(problem.numObstacleConstraints()), g_full(problem.numObstacleConstraints());
  condensed.obstacleConstraints(w.data(), g.data(), nullptr);
  problem.obstacleConstraints(z.data(), g_full.data(), nullptr);
  EXPECT_EQ(g, g_full);
  std::vector<double> c(problem.numDynamicsConstraints());
  problem.dynamicsConstraints(z.data(), c.data(), nullptr);
  for (double defect : c) EXPECT_NEAR(defect, 0.0, 1e-12);  // the dynamics hold by construction
}

TEST(CondensedProblem, AdjointGradientMatchesFiniteDifferences) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 5; ++trial) {
    const MpcProblem problem(randomProblem(rng, 6, 10));
    CondensedProblem condensed(problem);
    expectJacobianMatchesCentralDifferences(
        [&](const double* w, double* value, double* grad) { *value = condensed.cost(w, grad); }, 1,
        randomPoint(rng, condensed.numVariables()), 1e-5);
  }
}

TEST(CondensedProblem, ObstacleJacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 5; ++trial) {
    const MpcProblem problem(randomProblem(rng, 6, 10));
    CondensedProblem condensed(problem);
    const int n = condensed.numVariables();
    const int rows = condensed.numObstacleConstraints();
    ASSERT_GT(rows, 0);
    const std::vector<double> w = randomPoint(rng, n);
    expectJacobianMatchesCentralDifferences(
        [&](const double* point, double* g, double* jac) { condensed.obstacleConstraints(point, g, jac); }, rows, w,
        1e-5);
    // A node's position does not depend on the inputs after it.
    std::vector<double> g(rows), jac(static_cast<size_t>(rows) * n);
    condensed.obstacleConstraints(w.data(), g.data(), jac.data());
    for (int r = 0; r < rows; ++r) {
      const int node = problem.data().obstacles[r].node;
      for (int j = CondensedProblem::inputOffset(node); j < n; ++j) {
        EXPECT_EQ(jac[r * n + j], 0.0) << "trial " << trial << ", row " << r << ", variable " << j;
      }
    }
  }
}

// A drive past an obstacle towards a goal: both formulations solve to the
// same plan (same local optimum from the same start), condensed with the
// dynamics exact.
TEST(CondensedProblem, SlsqpReachesTheMultipleShootingOptimum) {
  MpcProblemData data;
  data.interval_slots = {5, 5, 10, 20, 20, 20, 20};
  data.initial = Pose{0.0, 0.0, 0.0};
  for (int i = 0; i <= 7; ++i) data.reference_states.push_back(Pose{0.8, 0.3, 0.0});
  data.reference_inputs.assign(7, Input{});
  data.obstacles = {{3, 0.2, 0.05, 0.15}, {4, 0.35, 0.1, 0.15}, {5, 0.5, 0.15, 0.15}};
  const MpcProblem problem(data);
  const std::vector<double> z0 = problem.rollout(std::vector<Input>(7, Input{0.3, 0.0}));
  SlsqpOptions options;
  options.max_evaluations = 1000;
  options.relative_tolerance = 1e-10;
  options.formulation = SlsqpFormulation::kMultipleShooting;
  const SlsqpResult shooting = solveSlsqp(problem, z0, options);
  options.formulation = SlsqpFormulation::kCondensed;
  const SlsqpResult condensed = solveSlsqp(problem, z0, options);
  ASSERT_TRUE(shooting.accepted);
  ASSERT_TRUE(condensed.accepted);
  EXPECT_NEAR(condensed.cost, shooting.cost, 1e-6 * shooting.cost);
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(condensed.z[MpcProblem::inputOffset(i)], shooting.z[MpcProblem::inputOffset(i)], 1e-3) << i;
    EXPECT_NEAR(condensed.z[MpcProblem::inputOffset(i) + 1], shooting.z[MpcProblem::inputOffset(i) + 1], 1e-3)
        << i;
  }
  std::vector<double> c(problem.numDynamicsConstraints());
  problem.dynamicsConstraints(condensed.z.data(), c.data(), nullptr);
  for (double defect : c) EXPECT_NEAR(defect, 0.0, 1e-12);
  EXPECT_LT(condensed.evaluations, options.max_evaluations);
}

}  // namespace
}  // namespace ugv
