#include "controller/mpc/mpc_problem.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "controller/mpc/shooting_interval.hpp"

namespace ugv {

MpcProblem::MpcProblem(MpcProblemData data) : data_(std::move(data)) {}

Pose MpcProblem::stateAt(const double* z, int node) const {
  if (node == 0) return data_.initial;
  const double* s = z + stateOffset(node);
  return Pose{s[0], s[1], s[2]};
}

double MpcProblem::cost(const double* z, double* grad) const {
  const int n = numVariables();
  if (grad) std::fill(grad, grad + n, 0.0);
  const MpcWeights& w = data_.weights;
  double total = 0.0;

  auto add_state_term = [&](int node, const std::array<double, 3>& q, double scale) {
    const Pose s = stateAt(z, node);
    const Pose& r = data_.reference_states[node];
    const double e[3] = {s.x - r.x, s.y - r.y, s.theta - r.theta};
    const double heading_scale =
        data_.heading_weight_scale.empty() ? 1.0 : data_.heading_weight_scale[node];
    for (int d = 0; d < 3; ++d) {
      const double weight = scale * q[d] * (d == 2 ? heading_scale : 1.0);
      total += weight * e[d] * e[d];
      if (grad) grad[stateOffset(node) + d] += 2.0 * weight * e[d];
    }
  };

  for (int i = 0; i < data_.intervals(); ++i) {
    const double m = data_.interval_slots[i];
    if (i > 0) add_state_term(i, w.state, m);  // s_0 is fixed: its term is constant
    const double* u = z + inputOffset(i);
    const Input& ur = data_.reference_inputs[i];
    const double eu[2] = {u[0] - ur.v, u[1] - ur.omega};
    const double prev[2] = {i == 0 ? data_.previous_input.v : z[inputOffset(i - 1)],
                            i == 0 ? data_.previous_input.omega : z[inputOffset(i - 1) + 1]};
    for (int d = 0; d < 2; ++d) {
      const double du = u[d] - prev[d];
      total += m * (w.input[d] * eu[d] * eu[d] + w.input_rate[d] * du * du);
      if (grad) {
        grad[inputOffset(i) + d] += 2.0 * m * (w.input[d] * eu[d] + w.input_rate[d] * du);
        if (i > 0) grad[inputOffset(i - 1) + d] -= 2.0 * m * w.input_rate[d] * du;
      }
    }
  }
  add_state_term(data_.intervals(), w.terminal, 1.0);
  return total;
}

void MpcProblem::dynamicsConstraints(const double* z, double* c, double* jac) const {
  const int n = numVariables();
  if (jac) std::fill(jac, jac + numDynamicsConstraints() * n, 0.0);
  for (int i = 0; i < data_.intervals(); ++i) {
    const double* u = z + inputOffset(i);
    const IntervalStep step =
        integrateInterval(stateAt(z, i), Input{u[0], u[1]}, data_.ts_s, data_.interval_slots[i]);
    const Pose next = stateAt(z, i + 1);
    c[3 * i + 0] = next.x - step.end.x;
    c[3 * i + 1] = next.y - step.end.y;
    c[3 * i + 2] = next.theta - step.end.theta;
    if (!jac) continue;
    for (int r = 0; r < 3; ++r) {
      double* row = jac + (3 * i + r) * n;
      row[stateOffset(i + 1) + r] = 1.0;
      if (i > 0) {
        for (int col = 0; col < 3; ++col) row[stateOffset(i) + col] = -step.d_state(r, col);
      }
      for (int col = 0; col < 2; ++col) row[inputOffset(i) + col] = -step.d_input(r, col);
    }
  }
}

void MpcProblem::obstacleConstraints(const double* z, double* g, double* jac) const {
  const int n = numVariables();
  const int count = numObstacleConstraints();
  if (jac) std::fill(jac, jac + count * n, 0.0);
  for (int j = 0; j < count; ++j) {
    const NodeObstacleConstraint& o = data_.obstacles[j];
    const Pose s = stateAt(z, o.node);
    const double dx = s.x - o.x, dy = s.y - o.y;
    g[j] = o.min_distance * o.min_distance - (dx * dx + dy * dy);
    if (jac) {
      jac[j * n + stateOffset(o.node) + 0] = -2.0 * dx;
      jac[j * n + stateOffset(o.node) + 1] = -2.0 * dy;
    }
  }
}

std::vector<double> MpcProblem::rollout(const std::vector<Input>& inputs) const {
  std::vector<double> z(numVariables());
  Pose s = data_.initial;
  for (int i = 0; i < data_.intervals(); ++i) {
    z[inputOffset(i)] = inputs[i].v;
    z[inputOffset(i) + 1] = inputs[i].omega;
    s = integrateInterval(s, inputs[i], data_.ts_s, data_.interval_slots[i]).end;
    z[stateOffset(i + 1)] = s.x;
    z[stateOffset(i + 1) + 1] = s.y;
    z[stateOffset(i + 1) + 2] = s.theta;
  }
  return z;
}

double MpcProblem::maxViolation(const double* z) const {
  // std::max drops NaN silently, so non-finite iterates are caught up front.
  if (!std::all_of(z, z + numVariables(), [](double v) { return std::isfinite(v); })) {
    return HUGE_VAL;
  }
  double worst = 0.0;
  std::vector<double> c(numDynamicsConstraints());
  dynamicsConstraints(z, c.data(), nullptr);
  for (double v : c) worst = std::max(worst, std::abs(v));
  for (const NodeObstacleConstraint& o : data_.obstacles) {
    const Pose s = stateAt(z, o.node);
    worst = std::max(worst, o.min_distance - std::hypot(s.x - o.x, s.y - o.y));
  }
  return worst;
}

}  // namespace ugv
