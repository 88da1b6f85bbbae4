// Solving, the MPC's fourth stage: an MpcProblem by NLopt's SLSQP, using the
// problem's analytic gradients and Jacobians, then (an option) a polish pass.
//
// SLSQP's cost-change test can stop a few millimetres short of feasibility;
// a second pass from there with a tight tolerance and the remaining
// evaluation budget usually closes the gap, and is cheaper than a fallback.
//
// Only deterministic caps (function evaluations) are used unless a time cap is
// set explicitly: a wall-clock cap would make results depend on machine load,
// so ugv_sim and lockstep runs leave it at 0. The time cap is a Deadline
// (deadline.hpp) shared by both passes: the polish pass gets what the first
// left, not a budget of its own. NLopt has been reported to return NaN
// iterates when MAXTIME_REACHED fires, so every result is checked for
// finiteness and feasibility here rather than trusted.
//
// Both caps return the best iterate NLopt has seen, not the last one: the
// one of lowest cost among those within constraint_tolerance, or, if none
// is, the least infeasible. That result is accepted when it is within
// acceptance_tolerance, so a capped solve still sends a plan.
#pragma once

#include <vector>

#include "controller/deadline.hpp"
#include "controller/mpc/mpc_problem.hpp"

namespace ugv {

/// What SLSQP iterates on. Both have the same optimum; they differ in the
/// path SLSQP takes to it, and in its cost.
enum class SlsqpFormulation {
  /// The interval inputs alone, the states rolled out from them
  /// (condensed_problem.hpp): 2K variables, no equality constraints.
  kCondensed,
  /// MpcProblem as it is, the paper's multiple shooting: 5K variables, 3K
  /// dynamics equalities. About 5 times the cost on the guided grid.
  kMultipleShooting
};

const char* toString(SlsqpFormulation formulation);

struct SlsqpOptions {
  /// Condensed by default: it brings the guided grid's solve within the
  /// real-time slot (README, Results; docs/design.md, "Condensed solve").
  SlsqpFormulation formulation = SlsqpFormulation::kCondensed;
  /// Evaluation cap (objective evaluations, NLopt's maxeval). Deterministic.
  int max_evaluations = 100;
  /// Wall-clock cap in ms on the whole plan (MpcPlanner::plan: guidance,
  /// warm start and both solver passes); 0 disables it. For real-time mode
  /// only (controller.mpc.max_solve_time_ms).
  double max_time_ms = 0.0;
  /// Relative cost change at which SLSQP stops (NLopt ftol_rel). 1e-4 is
  /// about 0.1 mm of tracking error on the MPC's cost scale, and a third of
  /// the evaluations of 1e-6.
  double relative_tolerance = 1e-4;
  /// Tolerance NLopt applies to each constraint.
  double constraint_tolerance = 1e-6;
  /// A result is accepted (feasible) when every constraint holds within
  /// this, metres of penetration or of dynamics defect, radians.
  double acceptance_tolerance = 1e-3;
  /// Polish a converged result that is not accepted: solve again from it
  /// with polish_relative_tolerance, within the same evaluation cap.
  bool polish = true;
  double polish_relative_tolerance = 1e-10;
};

enum class SlsqpStatus {
  kConverged,     ///< NLopt reported success (a tolerance was met)
  kEvaluationCap, ///< stopped by max_evaluations
  kTimeCap,       ///< stopped by the deadline (max_time_ms), possibly before any evaluation
  kRoundoffLimited, ///< NLopt stopped on round-off; the iterate may still be usable
  kFailed         ///< NLopt error, exception or non-finite iterate
};

const char* toString(SlsqpStatus status);

struct SlsqpResult {
  SlsqpStatus status = SlsqpStatus::kFailed;
  std::vector<double> z;  ///< final iterate (size n); meaningful unless kFailed
  double cost = 0.0;
  int evaluations = 0;    ///< objective evaluations, both passes
  int nlopt_code = 0;     ///< raw nlopt_result, for logs
  /// problem.maxViolation(z), infinite when kFailed.
  double max_violation = 0.0;
  bool polished = false;  ///< the polish pass ran
  /// Every constraint holds within the options' acceptance_tolerance.
  bool accepted = false;
};

/// Runs SLSQP from z0 (size problem.numVariables()) within the input bounds
/// of problem.data().limits (z0 is clamped into them), and the polish pass
/// when asked for and needed, both before `deadline`. A deadline already
/// past runs neither: the result is z0 itself (kTimeCap, 0 evaluations),
/// accepted if it is feasible. Thread-compatible: no shared state; each call
/// builds its own NLopt object.
SlsqpResult solveSlsqp(const MpcProblem& problem, std::vector<double> z0, const SlsqpOptions& options,
                       const Deadline& deadline);

/// As above, with options.max_time_ms from now as the deadline.
inline SlsqpResult solveSlsqp(const MpcProblem& problem, std::vector<double> z0, const SlsqpOptions& options) {
  return solveSlsqp(problem, std::move(z0), options, Deadline::in(options.max_time_ms));
}

}  // namespace ugv
