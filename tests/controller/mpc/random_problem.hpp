// Random MPC problems for the derivative checks: a non-uniform grid, heading
// weight scales and obstacle constraints at every other node, so that every
// term of the cost and every constraint has a gradient to check.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "controller/mpc/mpc_problem.hpp"

namespace ugv {
namespace testing_support {

inline MpcProblemData randomProblem(std::mt19937_64& rng, int intervals, int slots) {
  std::uniform_real_distribution<double> pos(-2.0, 2.0), ang(-3.0, 3.0), vel(-1.0, 1.0);
  MpcProblemData data;
  data.ts_s = 0.01;
  data.interval_slots.assign(intervals, slots);
  data.interval_slots.back() = slots + 3;  // a non-uniform grid
  data.initial = Pose{pos(rng), pos(rng), ang(rng)};
  data.previous_input = Input{vel(rng), vel(rng)};
  for (int i = 0; i <= intervals; ++i) data.reference_states.push_back({pos(rng), pos(rng), ang(rng)});
  for (int i = 0; i < intervals; ++i) data.reference_inputs.push_back({vel(rng), vel(rng)});
  for (int i = 0; i <= intervals; ++i) data.heading_weight_scale.push_back(0.1 + 0.2 * i);
  for (int i = 1; i <= intervals; i += 2) {
    data.obstacles.push_back({i, pos(rng), pos(rng), 0.7});
  }
  return data;
}

inline std::vector<double> randomPoint(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<double> z(n);
  for (double& v : z) v = u(rng);
  return z;
}

/// Checks an analytic Jacobian against central differences (step 1e-6) at
/// z: eval(point, values, jac) fills `rows` values and, when jac is
/// non-null, their Jacobian (rows x z.size(), row-major). A gradient is the
/// one-row case. Each entry must agree within relative_tolerance of
/// max(1, |difference quotient|).
template <class Eval>
void expectJacobianMatchesCentralDifferences(Eval&& eval, int rows, const std::vector<double>& z,
                                             double relative_tolerance) {
  const int n = static_cast<int>(z.size());
  std::vector<double> values(rows), jac(static_cast<size_t>(rows) * n);
  eval(z.data(), values.data(), jac.data());
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6;
    std::vector<double> zp = z, zm = z, vp(rows), vm(rows);
    zp[j] += h;
    zm[j] -= h;
    eval(zp.data(), vp.data(), nullptr);
    eval(zm.data(), vm.data(), nullptr);
    for (int r = 0; r < rows; ++r) {
      const double fd = (vp[r] - vm[r]) / (2 * h);
      EXPECT_NEAR(jac[r * n + j], fd, relative_tolerance * std::max(1.0, std::abs(fd)))
          << "row " << r << " column " << j;
    }
  }
}

}  // namespace testing_support
}  // namespace ugv
