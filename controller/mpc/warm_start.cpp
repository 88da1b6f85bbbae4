#include "controller/mpc/warm_start.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ugv {

namespace {

// Sum over the obstacle constraints of the squared depth inside the disc, m^2.
double squaredPenetration(const MpcProblem& problem, const std::vector<double>& z) {
  double penetration_sq = 0.0;
  for (const NodeObstacleConstraint& o : problem.data().obstacles) {
    const double* s = z.data() + MpcProblem::stateOffset(o.node);
    const double depth = o.min_distance - std::hypot(s[0] - o.x, s[1] - o.y);
    if (depth > 0.0) penetration_sq += depth * depth;
  }
  return penetration_sq;
}

}  // namespace

std::vector<Input> shiftedIntervalInputs(const std::vector<Input>& previous, const std::vector<int>& interval_slots,
                                         int shift_slots) {
  std::vector<Input> inputs;
  if (previous.empty()) return inputs;
  const size_t last = previous.size() - 1;
  size_t first_slot = static_cast<size_t>(std::max(shift_slots, 0));  // of interval i, in the previous plan
  for (int m : interval_slots) {
    inputs.push_back(previous[std::min(first_slot, last)]);
    first_slot += static_cast<size_t>(m);
  }
  return inputs;
}

RolledOutPlan rolledOut(const MpcProblem& problem, std::vector<Input> inputs) {
  RolledOutPlan plan;
  if (inputs.empty()) return plan;
  plan.z = problem.rollout(inputs);
  plan.inputs = std::move(inputs);
  return plan;
}

RolledOutPlan shiftedPlan(const MpcProblem& problem, const std::vector<Input>& previous,
                          const WarmStartOptions& options) {
  const std::vector<int>& grid = problem.data().interval_slots;
  RolledOutPlan shifted = rolledOut(problem, shiftedIntervalInputs(previous, grid));
  if (!options.advanced_plan || shifted.inputs.empty() || grid.empty() || grid.front() <= 1) return shifted;
  RolledOutPlan advanced = rolledOut(problem, shiftedIntervalInputs(previous, grid, grid.front()));
  // Never into an obstacle deeper than the one-slot shift goes: SQP from a
  // start inside a disc can find its linearised constraints inconsistent.
  if (squaredPenetration(problem, advanced.z) > squaredPenetration(problem, shifted.z)) return shifted;
  const double advanced_score = scoreRollout(problem, advanced.z, options.scoring);
  return advanced_score < scoreRollout(problem, shifted.z, options.scoring) ? advanced : shifted;
}

std::vector<Input> shiftedSlotInputs(const std::vector<Input>& previous, int horizon_slots) {
  if (previous.empty()) return std::vector<Input>(horizon_slots, Input{});
  std::vector<Input> inputs(previous.begin() + 1, previous.end());
  inputs.push_back(Input{});  // the plan runs out: end it stopped
  return inputs;
}

std::vector<std::vector<Input>> candidateInputs(const MpcProblemData& data, const std::vector<Input>& shifted_plan,
                                                bool motion_primitives) {
  std::vector<std::vector<Input>> candidates;
  if (!shifted_plan.empty()) candidates.push_back(shifted_plan);
  candidates.push_back(data.reference_inputs);
  if (!motion_primitives) return candidates;

  const int k = data.intervals();
  const InputLimits& limits = data.limits;
  // Face the last node's reference (or its opposite, to back up), turning in
  // place, then drive to it: the way out of a parked-beside-the-goal state,
  // from which no smooth small change of the plan reduces the cost.
  const Pose& goal = data.reference_states.back();
  const double dx = goal.x - data.initial.x, dy = goal.y - data.initial.y;
  for (double direction : {1.0, -1.0}) {
    const double facing = std::atan2(direction * dy, direction * dx);
    double turn = std::remainder(facing - data.initial.theta, 2.0 * 3.14159265358979323846);
    std::vector<Input> face_and_drive(k, Input{});
    int i = 0;
    for (; i < k && std::abs(turn) > 1e-9; ++i) {
      const double interval_s = data.interval_slots[i] * data.ts_s;
      const double omega = std::clamp(turn / interval_s, -limits.max_yaw_rate, limits.max_yaw_rate);
      face_and_drive[i].omega = omega;
      turn -= omega * interval_s;
    }
    double drive_s = 0.0;
    for (int j = i; j < k; ++j) drive_s += data.interval_slots[j] * data.ts_s;
    const double speed = drive_s > 0.0 ? std::min(limits.max_speed, std::hypot(dx, dy) / drive_s) : 0.0;
    for (; i < k; ++i) face_and_drive[i].v = direction * speed;
    candidates.push_back(std::move(face_and_drive));
  }
  const double speeds[] = {limits.max_speed, 0.5 * limits.max_speed, -0.5 * limits.max_speed};
  const double turn_fractions[] = {-1.0, -0.5, 0.0, 0.5, 1.0};
  for (double v : speeds) {
    for (double fraction : turn_fractions) {
      std::vector<Input> primitive(k, Input{v, 0.0});
      // Turn over the first half of the horizon (by time), then straight on.
      int half_slots = 0, slots = 0;
      for (int m : data.interval_slots) half_slots += m;
      for (int i = 0; i < k && 2 * slots < half_slots; slots += data.interval_slots[i], ++i) {
        primitive[i].omega = fraction * limits.max_yaw_rate;
      }
      candidates.push_back(std::move(primitive));
    }
  }
  return candidates;
}

double scoreRollout(const MpcProblem& problem, const std::vector<double>& z, const CandidateScoring& scoring) {
  return problem.cost(z.data(), nullptr) + scoring.penetration_penalty * squaredPenetration(problem, z);
}

BestCandidate bestCandidate(const MpcProblem& problem, const RolledOutPlan& shifted_plan, bool motion_primitives,
                            const CandidateScoring& scoring) {
  const auto candidates = candidateInputs(problem.data(), shifted_plan.inputs, motion_primitives);
  const bool has_shifted = !shifted_plan.inputs.empty();
  BestCandidate best;
  best.is_shifted_plan = has_shifted;
  double best_score = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const bool shifted = c == 0 && has_shifted;
    std::vector<double> z = shifted ? shifted_plan.z : problem.rollout(candidates[c]);
    const double score = scoreRollout(problem, z, scoring) * (shifted ? 1.0 - scoring.shifted_plan_preference : 1.0);
    if (score < best_score) {
      best_score = score;
      best.z = std::move(z);
      best.is_shifted_plan = shifted;
      best.scored = true;
    } else if (c == 0) {
      best.z = std::move(z);  // unscored so far: the first candidate stands in
    }
  }
  return best;
}

}  // namespace ugv
