// The MPC's analytic gradients and Jacobians against central finite
// differences, and the interval map against the plant's own Euler steps.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/unicycle.hpp"
#include "controller/mpc/mpc_problem.hpp"
#include "controller/mpc/shooting_interval.hpp"
#include "tests/controller/mpc/random_problem.hpp"

namespace ugv {
namespace {
using testing_support::expectJacobianMatchesCentralDifferences;
using testing_support::randomPoint;
using testing_support::randomProblem;

TEST(MpcProblem, CostGradientMatchesFiniteDifferences) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const MpcProblem problem(randomProblem(rng, 6, 10));
    expectJacobianMatchesCentralDifferences(
        [&](const double* z, double* value, double* grad) { *value = problem.cost(z, grad); }, 1,
        randomPoint(rng, problem.numVariables()), 1e-5);
  }
}

void expectJacobianMatches(const MpcProblem& problem, int rows, const std::vector<double>& z,
                           void (MpcProblem::*eval)(const double*, double*, double*) const) {
  expectJacobianMatchesCentralDifferences(
      [&](const double* point, double* values, double* jac) { (problem.*eval)(point, values, jac); }, rows, z,
      1e-6);
}

TEST(MpcProblem, DynamicsJacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const MpcProblem problem(randomProblem(rng, 5, 10));
    expectJacobianMatches(problem, problem.numDynamicsConstraints(),
                          randomPoint(rng, problem.numVariables()),
                          &MpcProblem::dynamicsConstraints);
  }
}

TEST(MpcProblem, ObstacleJacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 5; ++trial) {
    const MpcProblem problem(randomProblem(rng, 6, 10));
    ASSERT_GT(problem.numObstacleConstraints(), 0);
    expectJacobianMatches(problem, problem.numObstacleConstraints(),
                          randomPoint(rng, problem.numVariables()),
                          &MpcProblem::obstacleConstraints);
  }
}

TEST(ShootingInterval, EqualsRepeatedPlantEulerSteps) {
  const Pose start{0.3, -0.2, 1.1};
  const Input u{0.8, -1.7};
  Pose s = start;
  for (int m = 0; m < 10; ++m) s = stepUnicycle(s, u, 0.01);
  const IntervalStep step = integrateInterval(start, u, 0.01, 10);
  EXPECT_NEAR(step.end.x, s.x, 1e-14);
  EXPECT_NEAR(step.end.y, s.y, 1e-14);
  EXPECT_NEAR(step.end.theta, s.theta, 1e-14);
}

TEST(MpcProblem, RolloutSatisfiesDynamicsExactly) {
  std::mt19937_64 rng(17);
  const MpcProblem problem(randomProblem(rng, 10, 10));
  std::vector<Input> inputs(10, Input{0.5, 0.3});
  const std::vector<double> z = problem.rollout(inputs);
  std::vector<double> c(problem.numDynamicsConstraints());
  problem.dynamicsConstraints(z.data(), c.data(), nullptr);
  for (double v : c) EXPECT_EQ(v, 0.0);
}

TEST(MpcProblem, MaxViolationFlagsNonFiniteIterates) {
  std::mt19937_64 rng(19);
  const MpcProblem problem(randomProblem(rng, 4, 10));
  std::vector<double> z = problem.rollout(std::vector<Input>(4, Input{}));
  z[3] = std::nan("");
  EXPECT_TRUE(std::isinf(problem.maxViolation(z.data())));
}

}  // namespace
}  // namespace ugv
