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
using testing_support::randomPoint;
using testing_support::randomProblem;

TEST(MpcProblem, CostGradientMatchesFiniteDifferences) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const MpcProblem problem(randomProblem(rng, 6, 10));
    const int n = problem.numVariables();
    std::vector<double> z = randomPoint(rng, n), grad(n);
    problem.cost(z.data(), grad.data());
    for (int j = 0; j < n; ++j) {
      const double h = 1e-6;
      std::vector<double> zp = z, zm = z;
      zp[j] += h;
      zm[j] -= h;
      const double fd = (problem.cost(zp.data(), nullptr) - problem.cost(zm.data(), nullptr)) / (2 * h);
      EXPECT_NEAR(grad[j], fd, 1e-5 * std::max(1.0, std::abs(fd))) << "variable " << j;
    }
  }
}

void expectJacobianMatches(const MpcProblem& problem, int rows, std::vector<double> z,
                           void (MpcProblem::*eval)(const double*, double*, double*) const) {
  const int n = problem.numVariables();
  std::vector<double> values(rows), jac(rows * n);
  (problem.*eval)(z.data(), values.data(), jac.data());
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6;
    std::vector<double> zp = z, zm = z, vp(rows), vm(rows);
    zp[j] += h;
    zm[j] -= h;
    (problem.*eval)(zp.data(), vp.data(), nullptr);
    (problem.*eval)(zm.data(), vm.data(), nullptr);
    for (int r = 0; r < rows; ++r) {
      const double fd = (vp[r] - vm[r]) / (2 * h);
      EXPECT_NEAR(jac[r * n + j], fd, 1e-6 * std::max(1.0, std::abs(fd)))
          << "row " << r << " column " << j;
    }
  }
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
