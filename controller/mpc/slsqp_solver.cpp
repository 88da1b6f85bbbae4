#include "controller/mpc/slsqp_solver.hpp"

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>
#include <optional>

#include "controller/mpc/condensed_problem.hpp"

namespace ugv {

const char* toString(SlsqpStatus status) {
  switch (status) {
    case SlsqpStatus::kConverged: return "converged";
    case SlsqpStatus::kEvaluationCap: return "evaluation_cap";
    case SlsqpStatus::kTimeCap: return "time_cap";
    case SlsqpStatus::kRoundoffLimited: return "roundoff_limited";
    case SlsqpStatus::kFailed: return "failed";
  }
  return "?";
}

const char* toString(SlsqpFormulation formulation) {
  switch (formulation) {
    case SlsqpFormulation::kCondensed: return "condensed";
    case SlsqpFormulation::kMultipleShooting: return "multiple_shooting";
  }
  return "?";
}

namespace {

// What NLopt's callbacks evaluate: the condensed problem when there is one,
// else the multiple-shooting problem itself.
struct CallbackContext {
  const MpcProblem* problem;
  CondensedProblem* condensed;
  int evaluations = 0;
};

double objective(unsigned /*n*/, const double* x, double* grad, void* data) {
  auto* ctx = static_cast<CallbackContext*>(data);
  ++ctx->evaluations;
  return ctx->condensed ? ctx->condensed->cost(x, grad) : ctx->problem->cost(x, grad);
}

void dynamics(unsigned /*m*/, double* c, unsigned /*n*/, const double* z, double* jac,
              void* data) {
  static_cast<CallbackContext*>(data)->problem->dynamicsConstraints(z, c, jac);
}

void obstacles(unsigned /*m*/, double* g, unsigned /*n*/, const double* x, double* jac,
               void* data) {
  auto* ctx = static_cast<CallbackContext*>(data);
  if (ctx->condensed) {
    ctx->condensed->obstacleConstraints(x, g, jac);
  } else {
    ctx->problem->obstacleConstraints(x, g, jac);
  }
}

// The input bounds on NLopt's variables: every variable of the condensed
// problem is an input, (v, omega) in turn; multiple shooting bounds only the
// inputs among its states.
void inputBounds(const MpcProblem& problem, bool condensed, std::vector<double>& lower,
                 std::vector<double>& upper) {
  const int intervals = problem.data().intervals();
  const int n = condensed ? 2 * intervals : problem.numVariables();
  lower.assign(n, -HUGE_VAL);
  upper.assign(n, HUGE_VAL);
  const InputLimits& limits = problem.data().limits;
  for (int i = 0; i < intervals; ++i) {
    const int at = condensed ? CondensedProblem::inputOffset(i) : MpcProblem::inputOffset(i);
    lower[at] = -limits.max_speed;
    upper[at] = limits.max_speed;
    lower[at + 1] = -limits.max_yaw_rate;
    upper[at + 1] = limits.max_yaw_rate;
  }
}

// One SLSQP run, no polish, no acceptance.
SlsqpResult runSlsqp(const MpcProblem& problem, std::vector<double> z0, const SlsqpOptions& options,
                     const Deadline& deadline) {
  const int n = problem.numVariables();
  const bool condensing = options.formulation == SlsqpFormulation::kCondensed;
  std::vector<double> lower, upper;
  inputBounds(problem, false, lower, upper);
  for (int j = 0; j < n; ++j) z0[j] = std::clamp(z0[j], lower[j], upper[j]);

  std::optional<CondensedProblem> condensed;
  if (condensing) condensed.emplace(problem);
  CallbackContext ctx{&problem, condensed ? &*condensed : nullptr};
  SlsqpResult result;
  const double time_left_ms = deadline.remainingMs();
  if (time_left_ms <= 0.0) {
    // NLopt reads a maxtime <= 0 as no limit at all: out of time, z0 is the answer.
    result.status = SlsqpStatus::kTimeCap;
    result.cost = problem.cost(z0.data(), nullptr);
    result.z = std::move(z0);
  } else {
    std::vector<double> x = condensing ? condensed->inputsOf(z0) : std::move(z0);
    // NLopt's iterate as the multiple-shooting z the rest of the MPC reads.
    auto asZ = [&] { return condensing ? condensed->expand(x.data()) : std::move(x); };
    try {
      nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(x.size()));
      inputBounds(problem, condensing, lower, upper);
      opt.set_lower_bounds(lower);
      opt.set_upper_bounds(upper);
      opt.set_min_objective(objective, &ctx);
      if (!condensing) {
        opt.add_equality_mconstraint(
            dynamics, &ctx,
            std::vector<double>(problem.numDynamicsConstraints(), options.constraint_tolerance));
      }
      if (problem.numObstacleConstraints() > 0) {
        opt.add_inequality_mconstraint(
            obstacles, &ctx,
            std::vector<double>(problem.numObstacleConstraints(), options.constraint_tolerance));
      }
      opt.set_ftol_rel(options.relative_tolerance);
      opt.set_maxeval(options.max_evaluations);
      if (deadline.isSet()) opt.set_maxtime(time_left_ms * 1e-3);

      double cost = 0.0;
      const nlopt::result code = opt.optimize(x, cost);
      result.nlopt_code = static_cast<int>(code);
      result.cost = cost;
      result.z = asZ();
      switch (code) {
        case nlopt::MAXEVAL_REACHED: result.status = SlsqpStatus::kEvaluationCap; break;
        case nlopt::MAXTIME_REACHED: result.status = SlsqpStatus::kTimeCap; break;
        default: result.status = code > 0 ? SlsqpStatus::kConverged : SlsqpStatus::kFailed;
      }
    } catch (const nlopt::roundoff_limited&) {
      // optimize() has already written its last iterate into x; it is often
      // usable, so it goes through the same feasibility check as any result.
      result.status = SlsqpStatus::kRoundoffLimited;
      result.nlopt_code = static_cast<int>(nlopt::ROUNDOFF_LIMITED);
      result.z = asZ();
      result.cost = problem.cost(result.z.data(), nullptr);
    } catch (const std::exception&) {
      // nlopt::roundoff_limited, forced_stop, std::invalid_argument, ...:
      // the caller falls back to its previous plan.
      result.status = SlsqpStatus::kFailed;
      result.nlopt_code = static_cast<int>(nlopt::FAILURE);
    }
  }
  result.evaluations = ctx.evaluations;
  const bool finite = result.z.size() == static_cast<size_t>(n) && std::isfinite(result.cost) &&
                      std::all_of(result.z.begin(), result.z.end(),
                                  [](double v) { return std::isfinite(v); });
  if (!finite) result.status = SlsqpStatus::kFailed;
  return result;
}

}  // namespace

SlsqpResult solveSlsqp(const MpcProblem& problem, std::vector<double> z0, const SlsqpOptions& options,
                       const Deadline& deadline) {
  SlsqpResult result = runSlsqp(problem, std::move(z0), options, deadline);
  const int remaining = options.max_evaluations - result.evaluations;
  if (options.polish && result.status == SlsqpStatus::kConverged && remaining > 0 &&
      problem.maxViolation(result.z.data()) > options.acceptance_tolerance) {
    SlsqpOptions tight = options;
    tight.relative_tolerance = options.polish_relative_tolerance;
    tight.max_evaluations = remaining;
    const int used = result.evaluations;
    result = runSlsqp(problem, result.z, tight, deadline);
    result.evaluations += used;
    result.polished = true;
  }
  result.max_violation = result.status == SlsqpStatus::kFailed ? HUGE_VAL : problem.maxViolation(result.z.data());
  result.accepted = result.max_violation <= options.acceptance_tolerance;
  return result;
}

}  // namespace ugv
