#include "controller/mpc/condensed_problem.hpp"

#include <algorithm>

#include "controller/mpc/shooting_interval.hpp"

namespace ugv {

CondensedProblem::CondensedProblem(const MpcProblem& problem)
    : problem_(problem),
      w_(2 * problem.data().intervals()),
      z_(problem.numVariables()),
      a_(problem.data().intervals()),
      b_(problem.data().intervals()),
      full_gradient_(problem.numVariables()) {}

void CondensedProblem::rollOut(const double* w) {
  if (rolled_ && std::equal(w_.begin(), w_.end(), w)) return;
  const MpcProblemData& data = problem_.data();
  Pose s = data.initial;
  for (int i = 0; i < data.intervals(); ++i) {
    const Input u{w[inputOffset(i)], w[inputOffset(i) + 1]};
    const IntervalStep step = integrateInterval(s, u, data.ts_s, data.interval_slots[i]);
    a_[i] = step.d_state;
    b_[i] = step.d_input;
    s = step.end;
    z_[MpcProblem::inputOffset(i)] = u.v;
    z_[MpcProblem::inputOffset(i) + 1] = u.omega;
    z_[MpcProblem::stateOffset(i + 1)] = s.x;
    z_[MpcProblem::stateOffset(i + 1) + 1] = s.y;
    z_[MpcProblem::stateOffset(i + 1) + 2] = s.theta;
  }
  std::copy(w, w + w_.size(), w_.begin());
  rolled_ = true;
}

double CondensedProblem::cost(const double* w, double* grad) {
  rollOut(w);
  const double value = problem_.cost(z_.data(), grad ? full_gradient_.data() : nullptr);
  if (!grad) return value;
  const int intervals = problem_.data().intervals();
  Eigen::Vector3d lambda = Eigen::Map<const Eigen::Vector3d>(full_gradient_.data() + MpcProblem::stateOffset(intervals));
  for (int i = intervals - 1; i >= 0; --i) {
    const Eigen::Vector2d du = b_[i].transpose() * lambda;
    grad[inputOffset(i)] = full_gradient_[MpcProblem::inputOffset(i)] + du[0];
    grad[inputOffset(i) + 1] = full_gradient_[MpcProblem::inputOffset(i) + 1] + du[1];
    if (i > 0) {
      lambda = Eigen::Map<const Eigen::Vector3d>(full_gradient_.data() + MpcProblem::stateOffset(i)) +
               a_[i].transpose() * lambda;
    }
  }
  return value;
}

void CondensedProblem::obstacleConstraints(const double* w, double* g, double* jac) {
  rollOut(w);
  const int count = numObstacleConstraints();
  if (count == 0) return;
  if (!jac) {
    problem_.obstacleConstraints(z_.data(), g, nullptr);
    return;
  }
  const int n = numVariables();
  const int full_n = problem_.numVariables();
  full_jacobian_.resize(static_cast<size_t>(count) * full_n);
  problem_.obstacleConstraints(z_.data(), g, full_jacobian_.data());
  std::fill(jac, jac + count * n, 0.0);
  for (int j = 0; j < count; ++j) {
    const int node = problem_.data().obstacles[j].node;
    // Row vector d g_j / d s_node, carried back one interval at a time.
    Eigen::RowVector3d r = Eigen::Map<const Eigen::RowVector3d>(full_jacobian_.data() + j * full_n +
                                                               MpcProblem::stateOffset(node));
    for (int i = node - 1; i >= 0; --i) {
      const Eigen::RowVector2d du = r * b_[i];
      jac[j * n + inputOffset(i)] = du[0];
      jac[j * n + inputOffset(i) + 1] = du[1];
      r = r * a_[i];
    }
  }
}

std::vector<double> CondensedProblem::expand(const double* w) {
  rollOut(w);
  return z_;
}

std::vector<double> CondensedProblem::inputsOf(const std::vector<double>& z) const {
  std::vector<double> w(2 * problem_.data().intervals());
  for (int i = 0; i < problem_.data().intervals(); ++i) {
    w[inputOffset(i)] = z[MpcProblem::inputOffset(i)];
    w[inputOffset(i) + 1] = z[MpcProblem::inputOffset(i) + 1];
  }
  return w;
}

}  // namespace ugv
