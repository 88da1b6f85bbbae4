// One window of a unicycle path, optimised: the path guide's solver
// (path_guide.hpp), and what deploy/experiments/unicycle_path.py does offline.
//
// Over `steps` slots from a start state, the inputs are held over blocks of
// block_slots slots and chosen by SLSQP (NLopt, single shooting with exact
// gradients) to minimise the summed distance to the reference,
//   sum_m sqrt(|p_m - r_m|^2 + smoothing^2),
// subject to |v| <= V_max, |omega| <= W_max, every constrained (slot, disc)
// pair keeping the disc's radius from its centre, and the last state equal
// to `end` (where the window hands back to the path it was cut from). The
// search starts from `initial` (the inputs of that path), so the result is a
// local optimum on the same side of every obstacle.
//
// Constraints are only posted where the initial path or the reference comes
// within near_m of a disc, and only at every constraint_stride_slots-th step
// (on a disc widened by how far the path can bow in between); where a result
// comes within near_m / 2 of a disc elsewhere, or breaches one between two
// such steps, those pairs are added and the window solved again from that
// result, at most constraint_rounds times. The result is then checked
// against every disc at every slot (PathWindowResult::worst_violation).
//
// The state after step m is the plant's Euler step, as stepUnicycle.
#pragma once

#include <vector>

#include "common/types.hpp"
#include "controller/mpc/guidance/segment_disc.hpp"

namespace ugv {

struct PathWindowOptions {
  /// Slots each input is held: the problem has 2 ceil(steps / block_slots)
  /// variables, and SLSQP's work per iteration grows with their square
  /// times its rows (every variable's two bounds among them): NLopt's own
  /// code is 96 % of a window's solve, the cost and constraint callbacks 4 %.
  /// With 5 slots and near_m = 0.5 (unicycle_path.py's), a window's plan took
  /// 3-12 s instead of tenths (circle seed 21). 15 slots (the default) solve
  /// a window in about a third of the time of 10 and score alike: seeds
  /// 21-36, paired mean change +0.014 cm (circle) and +0.004 cm (eight),
  /// lock-step waits for the planner 0.27 / 0.2 s a run against 0.8 / 0.56;
  /// then, untuned, seeds 1-20 median (worst) 8.46 (8.80) / 14.47 (14.85) cm
  /// against 8.45 (8.85) / 14.48 (14.85), seeds 9301-9310 8.42 (8.70) /
  /// 14.50 (14.64) against 8.39 (8.69) / 14.53 (14.64). 20 slots cost the
  /// eight: seeds 21-28, 14.52 (14.78) against 14.48 (14.77) (NLopt's
  /// constraint tolerance then 1e-9, solvePathWindow). Neither a
  /// two-stage solve (20, then 10 from its result: SLSQP restarts its
  /// Hessian and took as many evaluations again) nor 10-slot blocks only
  /// near the discs (most of a window is within 0.3 m of one) saved much.
  int block_slots = 15;
  /// Constraints are posted at every constraint_stride_slots-th step (and
  /// the last), on discs widened by how far the path between two such steps
  /// can bow in (1.3 mm at 5 slots, 1 m/s, 140 deg/s and a 0.54 m disc); a
  /// breach between them adds its own pair in the next round. SLSQP's work
  /// per iteration grows with the pairs: 5 slots post a fifth of them and
  /// halve a window's solve (seeds 21-28, median of a run's waits in
  /// lock-step, circle / eight: 1.02 / 0.73 s against 2.39 / 1.69 s with
  /// 1), scoring alike (8.58 (8.95) / 14.48 (14.77) cm against 8.57 (8.96)
  /// / 14.45 (14.79)). 10 slots (5.3 mm) saved no more.
  int constraint_stride_slots = 5;
  /// SLSQP evaluations per round.
  int max_evaluations = 300;
  /// Pairs within this distance (m) of a disc get a constraint.
  double near_m = 0.2;
  /// Solves at most, each adding the pairs the last result came near.
  int constraint_rounds = 3;
  /// Smooths |error| at zero (m), so that the cost has a gradient on the reference.
  double smoothing_m = 1e-4;
  /// Relative tolerance on the cost (NLopt ftol_rel). 1e-6 scored as 1e-8
  /// (seeds 21-40, circle / eight: 8.55 (8.94) / 14.46 (14.78) cm against
  /// 8.55 (8.97) / 14.44 (14.78); seeds 21-28 with the 5-slot stride,
  /// 8.57 (8.99) / 14.47 (14.77) against 8.58 (8.95) / 14.48 (14.77)) in
  /// about 0.7 times the solve (lock-step waits 0.71 / 0.52 s against
  /// 1.02 / 0.73).
  double relative_tolerance = 1e-6;
  /// A result counts as feasible within this much (m, rad).
  double feasibility_tolerance = 1e-5;
};

struct PathWindowProblem {
  double ts_s = 0.01;
  InputLimits limits;
  Pose start;                                  ///< state before the first step
  std::vector<Pose> reference;                 ///< reference after each step (steps entries)
  std::vector<std::vector<GuideDisc>> discs;   ///< keep-out discs after each step (steps entries)
  Pose end;                                    ///< required state after the last step
  std::vector<Input> initial;                  ///< one input per step to start from

  int steps() const { return static_cast<int>(reference.size()); }
};

struct PathWindowResult {
  std::vector<Input> inputs;  ///< one per step
  std::vector<Pose> states;   ///< after each step
  double cost_m = 0.0;        ///< summed distance to the reference (m)
  double initial_cost_m = 0.0;
  int evaluations = 0;
  double worst_violation = 0.0;  ///< largest breach of any disc or of the end state
  bool feasible = false;         ///< worst_violation within the tolerance
};

/// Solves the window; never throws (an NLopt failure keeps its last iterate,
/// which the feasibility check then judges).
PathWindowResult solvePathWindow(const PathWindowProblem& problem, const PathWindowOptions& options = {});

/// The states after each step of `inputs` from `start` (stepUnicycle).
std::vector<Pose> rollOut(const Pose& start, const std::vector<Input>& inputs, double ts_s);

}  // namespace ugv
