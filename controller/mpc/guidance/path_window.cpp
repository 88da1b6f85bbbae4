#include "controller/mpc/guidance/path_window.hpp"

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>

#include "common/angles.hpp"
#include "common/unicycle.hpp"

namespace ugv {

std::vector<Pose> rollOut(const Pose& start, const std::vector<Input>& inputs, double ts_s) {
  std::vector<Pose> states;
  states.reserve(inputs.size());
  Pose s = start;
  for (const Input& u : inputs) states.push_back(s = stepUnicycle(s, u, ts_s));
  return states;
}

namespace {

struct Pair {
  int step;
  GuideDisc disc;
};

// The window as NLopt sees it: z = (v_0..v_{B-1}, omega_0..omega_{B-1}).
class WindowProblem {
 public:
  WindowProblem(const PathWindowProblem& p, const PathWindowOptions& o)
      : p_(p), o_(o), steps_(p.steps()), blocks_((steps_ + o.block_slots - 1) / o.block_slots) {}

  int variables() const { return 2 * blocks_; }
  int blockOf(int step) const { return std::min(step / o_.block_slots, blocks_ - 1); }

  std::vector<double> initialZ() const {
    std::vector<double> z(variables(), 0.0);
    std::vector<int> count(blocks_, 0);
    for (int m = 0; m < steps_; ++m) {
      const int b = blockOf(m);
      z[b] += p_.initial[m].v;
      z[blocks_ + b] += p_.initial[m].omega;
      ++count[b];
    }
    for (int b = 0; b < blocks_; ++b) {
      z[b] = std::clamp(z[b] / count[b], -p_.limits.max_speed, p_.limits.max_speed);
      z[blocks_ + b] = std::clamp(z[blocks_ + b] / count[b], -p_.limits.max_yaw_rate, p_.limits.max_yaw_rate);
    }
    return z;
  }

  std::vector<Input> inputs(const std::vector<double>& z) const {
    std::vector<Input> u(steps_);
    for (int m = 0; m < steps_; ++m) u[m] = Input{z[blockOf(m)], z[blocks_ + blockOf(m)]};
    return u;
  }

  // States after each step and, with jacobians, d(x, y, theta)/dz per step
  // (rows of variables() entries), cached for the last z: NLopt asks for the
  // cost and each constraint set at the same z in separate calls.
  void rollout(const double* z) {
    if (!x_.empty() && std::equal(z, z + variables(), last_z_.begin())) return;
    last_z_.assign(z, z + variables());
    const int n = variables();
    const double dt = p_.ts_s;
    x_.assign(steps_, 0.0);
    y_.assign(steps_, 0.0);
    theta_.assign(steps_, 0.0);
    jx_.assign(static_cast<size_t>(steps_) * n, 0.0);
    jy_.assign(static_cast<size_t>(steps_) * n, 0.0);
    jtheta_.assign(static_cast<size_t>(steps_) * n, 0.0);
    std::vector<double> rx(n, 0.0), ry(n, 0.0), dtheta(n, 0.0);  // running rows; dtheta: d theta_at / dz
    double x = p_.start.x, y = p_.start.y, theta = p_.start.theta;
    for (int m = 0; m < steps_; ++m) {
      const int b = blockOf(m);
      const double v = z[b], omega = z[blocks_ + b];
      const double c = std::cos(theta) * dt, s = std::sin(theta) * dt;
      rx[b] += c;
      ry[b] += s;
      for (int j = blocks_; j <= blocks_ + b; ++j) {
        rx[j] -= v * s * dtheta[j];
        ry[j] += v * c * dtheta[j];
      }
      x += v * c;
      y += v * s;
      theta += omega * dt;
      dtheta[blocks_ + b] += dt;
      x_[m] = x;
      y_[m] = y;
      theta_[m] = theta;
      std::copy(rx.begin(), rx.end(), jx_.begin() + static_cast<long>(m) * n);
      std::copy(ry.begin(), ry.end(), jy_.begin() + static_cast<long>(m) * n);
      std::copy(dtheta.begin(), dtheta.end(), jtheta_.begin() + static_cast<long>(m) * n);
    }
  }

  double cost(const double* z, double* grad) {
    rollout(z);
    const int n = variables();
    if (grad) std::fill(grad, grad + n, 0.0);
    double total = 0.0;
    for (int m = 0; m < steps_; ++m) {
      const double ex = x_[m] - p_.reference[m].x, ey = y_[m] - p_.reference[m].y;
      const double d = std::sqrt(ex * ex + ey * ey + o_.smoothing_m * o_.smoothing_m);
      total += d;
      if (!grad) continue;
      const double* gx = &jx_[static_cast<size_t>(m) * n];
      const double* gy = &jy_[static_cast<size_t>(m) * n];
      for (int j = 0; j < n; ++j) grad[j] += (ex * gx[j] + ey * gy[j]) / d;
    }
    return total;
  }

  // NLopt's form: c <= 0, c = radius^2 - |p - centre|^2.
  void clearance(double* c, const double* z, double* jac) {
    rollout(z);
    const int n = variables();
    for (size_t i = 0; i < pairs_.size(); ++i) {
      const Pair& q = pairs_[i];
      const double dx = x_[q.step] - q.disc.x, dy = y_[q.step] - q.disc.y;
      c[i] = q.disc.radius * q.disc.radius - dx * dx - dy * dy;
      if (!jac) continue;
      const double* gx = &jx_[static_cast<size_t>(q.step) * n];
      const double* gy = &jy_[static_cast<size_t>(q.step) * n];
      for (int j = 0; j < n; ++j) jac[i * n + j] = -2.0 * (dx * gx[j] + dy * gy[j]);
    }
  }

  void endState(double* c, const double* z, double* jac) {
    rollout(z);
    const int n = variables();
    const int last = steps_ - 1;
    c[0] = x_[last] - p_.end.x;
    c[1] = y_[last] - p_.end.y;
    c[2] = wrapAngle(theta_[last] - p_.end.theta);
    if (!jac) return;
    std::copy_n(&jx_[static_cast<size_t>(last) * n], n, jac);
    std::copy_n(&jy_[static_cast<size_t>(last) * n], n, jac + n);
    std::copy_n(&jtheta_[static_cast<size_t>(last) * n], n, jac + 2 * n);
  }

  /// Adds a constraint for every unconstrained pair within `near` of its
  /// disc along a path (`at(m)`: its position after step m), at every
  /// constraint_stride_slots-th step and the last; returns how many.
  template <class PositionAt>
  int constrainNear(const PositionAt& at, double near) {
    int added = 0;
    for (int m = 0; m < steps_; ++m) {
      if (!sampled(m)) continue;
      const Pose p = at(m);
      for (const GuideDisc& d : p_.discs[m]) {
        if (std::hypot(p.x - d.x, p.y - d.y) - d.radius < near) added += constrain(m, d);
      }
    }
    return added;
  }

  /// Adds a constraint for every unconstrained pair, sampled or not, that
  /// the path at z breaches; returns how many.
  int constrainBreaches(const double* z) {
    rollout(z);
    int added = 0;
    for (int m = 0; m < steps_; ++m) {
      for (const GuideDisc& d : p_.discs[m]) {
        if (std::hypot(x_[m] - d.x, y_[m] - d.y) < d.radius) added += constrain(m, d);
      }
    }
    return added;
  }

  /// As above, along the path at z.
  int constrainNearPathAt(const double* z, double near) {
    rollout(z);
    return constrainNear([this](int m) { return Pose{x_[m], y_[m], theta_[m]}; }, near);
  }

  /// The largest breach of any disc at any step, or of the end state.
  double worstViolation(const double* z) {
    rollout(z);
    double worst = 0.0;
    for (int m = 0; m < steps_; ++m) {
      for (const GuideDisc& d : p_.discs[m]) worst = std::max(worst, d.radius - std::hypot(x_[m] - d.x, y_[m] - d.y));
    }
    const int last = steps_ - 1;
    worst = std::max({worst, std::abs(x_[last] - p_.end.x), std::abs(y_[last] - p_.end.y),
                      std::abs(wrapAngle(theta_[last] - p_.end.theta))});
    return worst;
  }

  int pairs() const { return static_cast<int>(pairs_.size()); }

 private:
  bool sampled(int m) const { return (m + 1) % o_.constraint_stride_slots == 0 || m == steps_ - 1; }

  // The pair's disc, widened by how far the path between two samples can
  // bow into it: over T = stride * ts at speed <= V and turn rate <= W, the
  // chord between the samples passes within (V T)^2 / (8 R) of a circle
  // of radius R they both clear, and the arc bows V W T^2 / 8 off its chord.
  int constrain(int m, GuideDisc d) {
    const bool known =
        std::any_of(pairs_.begin(), pairs_.end(), [&](const Pair& q) { return q.step == m && q.disc.id == d.id; });
    if (known) return 0;
    const double t = o_.constraint_stride_slots * p_.ts_s, v = p_.limits.max_speed, w = p_.limits.max_yaw_rate;
    d.radius += (v * t) * (v * t) / (8.0 * d.radius) + v * w * t * t / 8.0;
    pairs_.push_back(Pair{m, d});
    return 1;
  }

  const PathWindowProblem& p_;
  const PathWindowOptions& o_;
  int steps_, blocks_;
  std::vector<Pair> pairs_;
  std::vector<double> last_z_, x_, y_, theta_, jx_, jy_, jtheta_;
};

struct Counted {
  WindowProblem* problem;
  int evaluations = 0;
};

double objective(unsigned, const double* z, double* grad, void* data) {
  auto* c = static_cast<Counted*>(data);
  ++c->evaluations;
  return c->problem->cost(z, grad);
}

void clearanceConstraints(unsigned, double* c, unsigned, const double* z, double* jac, void* data) {
  static_cast<Counted*>(data)->problem->clearance(c, z, jac);
}

void endConstraints(unsigned, double* c, unsigned, const double* z, double* jac, void* data) {
  static_cast<Counted*>(data)->problem->endState(c, z, jac);
}

}  // namespace

PathWindowResult solvePathWindow(const PathWindowProblem& problem, const PathWindowOptions& options) {
  PathWindowResult result;
  if (problem.steps() == 0 || problem.initial.size() != problem.reference.size() ||
      problem.discs.size() != problem.reference.size() || options.block_slots < 1) {
    result.worst_violation = HUGE_VAL;
    return result;
  }
  WindowProblem window(problem, options);
  const int n = window.variables();
  std::vector<double> z = window.initialZ();
  result.initial_cost_m = window.cost(z.data(), nullptr);
  const std::vector<Pose> start_path = rollOut(problem.start, problem.initial, problem.ts_s);
  window.constrainNear([&](int m) { return start_path[m]; }, options.near_m);
  window.constrainNear([&](int m) { return problem.reference[m]; }, options.near_m);
  std::vector<double> lower(n), upper(n);
  for (int j = 0; j < n; ++j) {
    const double limit = j < n / 2 ? problem.limits.max_speed : problem.limits.max_yaw_rate;
    lower[j] = -limit;
    upper[j] = limit;
  }
  const auto finite = [&z] { return std::all_of(z.begin(), z.end(), [](double v) { return std::isfinite(v); }); };
  Counted counted{&window};
  // NLopt hands back the cheapest point it evaluated within these
  // tolerances (or, if none was, the least infeasible one). At 1e-9, below
  // what SLSQP's iterates reach here (about 1e-8 on the end state), a start
  // that was itself feasible came back unchanged after 170 evaluations
  // (path_window_test's detour in 15-slot blocks); a tenth of the tolerance
  // the result is judged by keeps every point NLopt can hand back within it.
  const double constraint_tolerance = options.feasibility_tolerance / 10.0;
  for (int round = 0; round < options.constraint_rounds; ++round) {
    nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(n));
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_min_objective(objective, &counted);
    opt.add_equality_mconstraint(endConstraints, &counted, std::vector<double>(3, constraint_tolerance));
    if (window.pairs() > 0) {
      opt.add_inequality_mconstraint(clearanceConstraints, &counted, std::vector<double>(window.pairs(), constraint_tolerance));
    }
    opt.set_ftol_rel(options.relative_tolerance);
    opt.set_maxeval(options.max_evaluations);
    double cost = 0.0;
    try {
      opt.optimize(z, cost);
    } catch (const std::exception&) {
      // z holds the last iterate; the feasibility check below judges it.
    }
    if (!finite()) break;
    const int added = window.constrainNearPathAt(z.data(), options.near_m / 2) + window.constrainBreaches(z.data());
    if (added == 0) break;
  }
  result.evaluations = counted.evaluations;
  if (!finite()) {
    result.worst_violation = HUGE_VAL;
    return result;
  }
  result.inputs = window.inputs(z);
  result.states = rollOut(problem.start, result.inputs, problem.ts_s);
  result.cost_m = window.cost(z.data(), nullptr);
  result.worst_violation = window.worstViolation(z.data());
  result.feasible = result.worst_violation <= options.feasibility_tolerance;
  return result;
}

}  // namespace ugv
