#include "controller/mpc_planner.hpp"

#include <algorithm>
#include <cmath>

#include "common/angles.hpp"
#include "common/obstacle_motion.hpp"
#include "common/unicycle.hpp"

namespace ugv {

const char* toString(MpcStatus status) {
  switch (status) {
    case MpcStatus::kOptimal: return "optimal";
    case MpcStatus::kAcceptedAtCap: return "accepted_at_cap";
    case MpcStatus::kFallbackShifted: return "fallback_shifted";
    case MpcStatus::kFallbackStop: return "fallback_stop";
  }
  return "?";
}

MpcPlanner::MpcPlanner(const MpcOptions& options, const ReferenceTrajectory& reference)
    : options_(options), reference_(reference), guide_(options.detour) {}

MpcProblemData MpcPlanner::buildProblem(Slot k, const Pose& estimate,
                                        const std::vector<Obstacle>& obstacles_now) {
  const int m = options_.interval_slots;
  const int intervals = options_.horizon_slots / m;
  const double ts = options_.ts_s;

  MpcProblemData data;
  data.ts_s = ts;
  data.interval_slots = m;
  data.intervals = intervals;
  data.initial = Pose{estimate.x, estimate.y, wrapAngle(estimate.theta)};
  data.weights = options_.weights;
  data.previous_input = last_slot_inputs_.empty() ? Input{} : last_slot_inputs_.front();

  // Unwrap the reference headings into a continuous sequence that starts
  // within pi of the current heading, so squared errors equal wrapped ones.
  double previous_heading = data.initial.theta;
  double previous_raw = data.initial.theta;
  for (int i = 0; i <= intervals; ++i) {
    const double t = static_cast<double>(k + static_cast<Slot>(i) * m) * ts;
    Pose r = reference_.poseAt(t);
    const double raw = r.theta;
    r.theta = previous_heading + wrapAngle(raw - previous_raw);
    previous_heading = r.theta;
    previous_raw = raw;
    data.reference_states.push_back(r);
    if (i < intervals) data.reference_inputs.push_back(reference_.inputAt(t));
  }

  for (int i = 0; i <= intervals; ++i) {
    std::vector<GuideDisc> discs;
    for (const Obstacle& o : obstacles_now) {
      const Obstacle predicted = predictObstacle(o, i * m * ts);
      discs.push_back(GuideDisc{o.id, predicted.x, predicted.y, options_.safety_radius + o.radius});
    }
    Pose& r = data.reference_states[i];
    const Pose aim = guide_.guide(data.initial, r, discs);
    r.x = aim.x;
    r.y = aim.y;
  }
  guide_.endSlot();

  for (const Obstacle& o : obstacles_now) {
    const double min_distance = options_.safety_radius + o.radius;
    const double distance_now = std::hypot(o.x - estimate.x, o.y - estimate.y);
    for (int i = 1; i <= intervals; ++i) {
      const double t = i * m * ts;
      const Obstacle predicted = predictObstacle(o, t);
      const double gap = std::hypot(predicted.x - estimate.x, predicted.y - estimate.y) - min_distance;
      if (gap > options_.max_speed * t + options_.obstacle_prune_margin) continue;
      // Already inside the margin (noise, a delayed obstacle report): ask
      // only for a steady retreat, which stays feasible, instead of an
      // instant jump out, which would make every solve fail.
      const double required =
          distance_now < min_distance
              ? std::min(min_distance, distance_now + 0.25 * options_.max_speed * t)
              : min_distance;
      data.obstacles.push_back(NodeObstacleConstraint{i, predicted.x, predicted.y, required});
    }
  }
  return data;
}

std::vector<Input> MpcPlanner::shiftedIntervalInputs() const {
  std::vector<Input> inputs;
  if (last_slot_inputs_.empty()) return inputs;
  const int m = options_.interval_slots;
  const size_t last = last_slot_inputs_.size() - 1;
  for (int i = 0; i < options_.horizon_slots / m; ++i) {
    inputs.push_back(last_slot_inputs_[std::min<size_t>(1 + static_cast<size_t>(i) * m, last)]);
  }
  return inputs;
}

std::vector<Input> MpcPlanner::shiftedSlotInputs() const {
  if (last_slot_inputs_.empty()) return std::vector<Input>(options_.horizon_slots, Input{});
  std::vector<Input> inputs(last_slot_inputs_.begin() + 1, last_slot_inputs_.end());
  inputs.push_back(Input{});  // the plan runs out: end it stopped
  return inputs;
}

namespace {

void relieveHeadingWeights(MpcProblemData& data, const std::vector<double>& z, double relief_distance) {
  if (relief_distance <= 0.0) return;
  data.heading_weight_scale.assign(data.intervals + 1, 1.0);
  for (int i = 1; i <= data.intervals; ++i) {
    // Only a resting goal decouples heading from position; along a moving
    // reference the heading is what keeps the robot driving forwards.
    const Input& feed_forward = data.reference_inputs[std::min(i, data.intervals - 1)];
    if (std::abs(feed_forward.v) > 1e-9 || std::abs(feed_forward.omega) > 1e-9) continue;
    const double* s = z.data() + MpcProblem::stateOffset(i);
    const Pose& r = data.reference_states[i];
    const double e = std::hypot(s[0] - r.x, s[1] - r.y) / relief_distance;
    data.heading_weight_scale[i] = 1.0 / (1.0 + e * e);
  }
}

}  // namespace

MpcPlan MpcPlanner::plan(Slot k, const Pose& estimate, const std::vector<Obstacle>& obstacles_now) {
  MpcProblemData data = buildProblem(k, estimate, obstacles_now);
  const WarmStartOptions warm{options_.motion_primitives, 1e5, options_.max_speed,
                              options_.max_yaw_rate};
  std::vector<double> z0 = bestWarmStart(MpcProblem(data), shiftedIntervalInputs(), warm);
  relieveHeadingWeights(data, z0, options_.heading_relief_distance_m);
  const MpcProblem problem(std::move(data));
  SlsqpOptions slsqp;
  slsqp.max_evaluations = options_.max_evaluations;
  slsqp.max_time_ms = options_.max_solve_time_ms;
  slsqp.max_speed = options_.max_speed;
  slsqp.max_yaw_rate = options_.max_yaw_rate;

  const SlsqpResult solved = solveSlsqp(problem, std::move(z0), slsqp);

  MpcPlan result;
  result.solver_status = solved.status;
  result.evaluations = solved.evaluations;
  result.obstacle_constraints = problem.numObstacleConstraints();
  result.max_violation =
      solved.status == SlsqpStatus::kFailed ? HUGE_VAL : problem.maxViolation(solved.z.data());

  const int m = options_.interval_slots;
  if (result.max_violation <= options_.acceptance_tolerance) {
    result.status = solved.status == SlsqpStatus::kConverged ? MpcStatus::kOptimal
                                                             : MpcStatus::kAcceptedAtCap;
    result.cost = solved.cost;
    for (int i = 0; i < problem.data().intervals; ++i) {
      const Input u{solved.z[MpcProblem::inputOffset(i)], solved.z[MpcProblem::inputOffset(i) + 1]};
      result.slot_inputs.insert(result.slot_inputs.end(), m, u);
    }
  } else {
    result.status = last_slot_inputs_.empty() ? MpcStatus::kFallbackStop
                                              : MpcStatus::kFallbackShifted;
    result.slot_inputs = shiftedSlotInputs();
    ++fallbacks_;
  }

  Pose s = problem.data().initial;
  result.node_states.push_back(s);
  for (size_t j = 0; j < result.slot_inputs.size(); ++j) {
    s = stepUnicycle(s, result.slot_inputs[j], options_.ts_s);
    if ((j + 1) % m == 0) result.node_states.push_back(s);
  }
  last_slot_inputs_ = result.slot_inputs;
  return result;
}

}  // namespace ugv
