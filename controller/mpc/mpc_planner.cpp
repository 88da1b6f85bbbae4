#include "controller/mpc/mpc_planner.hpp"

#include <algorithm>
#include <cmath>

#include <spdlog/spdlog.h>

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
    case MpcStatus::kFallbackWarmStart: return "fallback_warm_start";
  }
  return "?";
}

namespace {

// How far a unicycle at `s` can move away from obstacle `o` within t seconds:
// it turns at full yaw rate until its forward or backward axis points away
// from the obstacle (psi radians to go), driving at full speed all the while:
//   P(t) = V/W (sin psi - sin(psi - W t))   for t <= psi / W,
//   P(t) = V/W sin psi + V (t - psi / W)     after.
// With the axis already pointing away (psi = 0) that is V t; side-on
// (psi = pi/2) it is only about V W t^2 / 2 at first, since a unicycle cannot
// back away before it has turned.
double reachableRetreat(const Pose& s, const Obstacle& o, double t, const InputLimits& limits) {
  const double away = std::atan2(s.y - o.y, s.x - o.x);
  const double off_axis = std::abs(wrapAngle(away - s.theta));  // forward axis, [0, pi]
  const double psi = std::min(off_axis, kPi - off_axis);         // or the backward one
  const double v = limits.max_speed;
  const double w = limits.max_yaw_rate;
  const double aligned_s = psi / w;
  if (t <= aligned_s) return v / w * (std::sin(psi) - std::sin(psi - w * t));
  return v / w * std::sin(psi) + v * (t - aligned_s);
}

}  // namespace

std::vector<int> defaultShootingGrid(int horizon_slots) {
  std::vector<int> grid;
  int covered = 0;
  for (int size : {5, 5, 10}) {
    if (covered >= horizon_slots) break;
    grid.push_back(std::min(size, horizon_slots - covered));
    covered += grid.back();
  }
  while (covered < horizon_slots) {
    grid.push_back(std::min(20, horizon_slots - covered));
    covered += grid.back();
  }
  return grid;
}

MpcPlanner::MpcPlanner(const MpcOptions& options, const ReferenceTrajectory& reference)
    : options_(options),
      reference_(reference),
      grid_(options.problem.interval_slots.empty() ? defaultShootingGrid(options.problem.horizon_slots)
                                                   : options.problem.interval_slots),
      route_(options.guidance.route, reference, options.problem.safety_radius, options.limits),
      guide_(options.guidance.detour) {
  node_offsets_.push_back(0);
  for (int m : grid_) node_offsets_.push_back(node_offsets_.back() + m);
}

MpcProblemData MpcPlanner::buildProblem(Slot k, const Pose& estimate,
                                        const std::vector<Obstacle>& obstacles_now) {
  const int intervals = static_cast<int>(grid_.size());
  const MpcProblemOptions& problem = options_.problem;
  const double ts = problem.ts_s;

  MpcProblemData data;
  data.ts_s = ts;
  data.interval_slots = grid_;
  data.initial = Pose{estimate.x, estimate.y, wrapAngle(estimate.theta)};
  data.weights = problem.weights;
  data.limits = options_.limits;
  data.previous_input = last_slot_inputs_.empty() ? Input{} : last_slot_inputs_.front();

  // Unwrap the reference headings into a continuous sequence that starts
  // within pi of the current heading, so squared errors equal wrapped ones.
  double previous_heading = data.initial.theta;
  double previous_raw = data.initial.theta;
  for (int i = 0; i <= intervals; ++i) {
    const double t = static_cast<double>(k + node_offsets_[i]) * ts;
    Pose r = reference_.poseAt(t);
    const double raw = r.theta;
    r.theta = previous_heading + wrapAngle(raw - previous_raw);
    previous_heading = r.theta;
    previous_raw = raw;
    data.reference_states.push_back(r);
    if (i < intervals) data.reference_inputs.push_back(reference_.inputAt(t));
  }

  route_.update(k, static_cast<double>(k) * ts, data.initial, obstacles_now);
  for (int i = 0; i <= intervals; ++i) {
    const double t = static_cast<double>(k + node_offsets_[i]) * ts;
    Pose& r = data.reference_states[i];
    const Pose target = route_.routeTarget(t, r);
    r.x = target.x;
    r.y = target.y;
  }

  for (int i = intervals; i >= 0; --i) {  // farthest first: it picks the side
    std::vector<GuideDisc> discs;
    for (const Obstacle& o : obstacles_now) {
      const Obstacle predicted = predictObstacle(o, node_offsets_[i] * ts);
      discs.push_back(GuideDisc{o.id, predicted.x, predicted.y, problem.safety_radius + o.radius});
    }
    Pose& r = data.reference_states[i];
    const Pose aim = guide_.guide(data.initial, r, discs);
    r.x = aim.x;
    r.y = aim.y;
  }
  guide_.endSlot();

  for (const Obstacle& o : obstacles_now) {
    const double min_distance = problem.safety_radius + o.radius;
    const double distance_now = std::hypot(o.x - estimate.x, o.y - estimate.y);
    for (int i = 1; i <= intervals; ++i) {
      const double t = node_offsets_[i] * ts;
      const Obstacle predicted = predictObstacle(o, t);
      const double gap = std::hypot(predicted.x - estimate.x, predicted.y - estimate.y) - min_distance;
      if (gap > options_.limits.max_speed * t + problem.obstacle_prune_margin_m) continue;
      // Already inside the margin (noise, a delayed obstacle report): ask
      // only for a quarter of the retreat the robot can make, which stays
      // feasible, instead of an instant jump out, which would make every
      // solve fail.
      const double required =
          distance_now < min_distance
              ? std::min(min_distance, distance_now + 0.25 * reachableRetreat(estimate, o, t, options_.limits))
              : min_distance;
      data.obstacles.push_back(NodeObstacleConstraint{i, predicted.x, predicted.y, required});
    }
  }
  return data;
}

std::vector<Input> MpcPlanner::shiftedIntervalInputs() const {
  std::vector<Input> inputs;
  if (last_slot_inputs_.empty()) return inputs;
  const size_t last = last_slot_inputs_.size() - 1;
  for (size_t i = 0; i < grid_.size(); ++i) {
    inputs.push_back(last_slot_inputs_[std::min<size_t>(1 + node_offsets_[i], last)]);
  }
  return inputs;
}

std::vector<Input> MpcPlanner::shiftedSlotInputs() const {
  if (last_slot_inputs_.empty()) return std::vector<Input>(options_.problem.horizon_slots, Input{});
  std::vector<Input> inputs(last_slot_inputs_.begin() + 1, last_slot_inputs_.end());
  inputs.push_back(Input{});  // the plan runs out: end it stopped
  return inputs;
}

namespace {

void relieveHeadingWeights(MpcProblemData& data, const std::vector<double>& z, double relief_distance) {
  if (relief_distance <= 0.0) return;
  data.heading_weight_scale.assign(data.intervals() + 1, 1.0);
  for (int i = 1; i <= data.intervals(); ++i) {
    // Only a resting goal decouples heading from position; along a moving
    // reference the heading is what keeps the robot driving forwards.
    const Input& feed_forward = data.reference_inputs[std::min(i, data.intervals() - 1)];
    if (std::abs(feed_forward.v) > 1e-9 || std::abs(feed_forward.omega) > 1e-9) continue;
    const double* s = z.data() + MpcProblem::stateOffset(i);
    const Pose& r = data.reference_states[i];
    const double e = std::hypot(s[0] - r.x, s[1] - r.y) / relief_distance;
    data.heading_weight_scale[i] = 1.0 / (1.0 + e * e);
  }
}

}  // namespace

MpcPlan MpcPlanner::plan(Slot k, const Pose& estimate, const std::vector<Obstacle>& obstacles_now) {
  const long replans_before = route_.replans();
  MpcProblemData data = buildProblem(k, estimate, obstacles_now);
  const int route = !route_.active() ? 0 : route_.replans() > replans_before ? 2 : 1;
  const WarmStart warm_start = bestWarmStart(MpcProblem(data), shiftedIntervalInputs(), options_.warm_start);
  std::vector<double> z0 = warm_start.z;
  relieveHeadingWeights(data, z0, options_.problem.heading_relief_distance_m);
  const MpcProblem problem(std::move(data));
  const SlsqpOptions& slsqp = options_.solver;

  SlsqpResult solved = solveSlsqp(problem, std::move(z0), slsqp);
  // SLSQP's cost-change test can stop a few millimetres short of feasibility;
  // a second pass from there with a tight tolerance and the remaining
  // evaluation budget usually closes the gap, and is cheaper than a fallback.
  const int remaining = slsqp.max_evaluations - solved.evaluations;
  if (solved.status == SlsqpStatus::kConverged && remaining > 0 &&
      problem.maxViolation(solved.z.data()) > slsqp.acceptance_tolerance) {
    SlsqpOptions tight = slsqp;
    tight.relative_tolerance = 1e-10;
    tight.max_evaluations = remaining;
    const int used = solved.evaluations;
    solved = solveSlsqp(problem, solved.z, tight);
    solved.evaluations += used;
  }

  MpcPlan result;
  result.route = route;
  result.solver_status = solved.status;
  result.evaluations = solved.evaluations;
  result.obstacle_constraints = problem.numObstacleConstraints();
  result.max_violation =
      solved.status == SlsqpStatus::kFailed ? HUGE_VAL : problem.maxViolation(solved.z.data());

  const auto intervalsToSlots = [&](const std::vector<double>& z) {
    std::vector<Input> slots;
    for (int i = 0; i < problem.data().intervals(); ++i) {
      slots.insert(slots.end(), grid_[i], Input{z[MpcProblem::inputOffset(i)], z[MpcProblem::inputOffset(i) + 1]});
    }
    return slots;
  };
  if (result.max_violation <= slsqp.acceptance_tolerance) {
    result.status = solved.status == SlsqpStatus::kConverged ? MpcStatus::kOptimal
                                                             : MpcStatus::kAcceptedAtCap;
    result.cost = solved.cost;
    result.slot_inputs = intervalsToSlots(solved.z);
  } else {
    if (warm_start.scored && !warm_start.is_shifted_plan) {
      result.status = MpcStatus::kFallbackWarmStart;
      result.slot_inputs = intervalsToSlots(warm_start.z);
    } else if (!last_slot_inputs_.empty()) {
      result.status = MpcStatus::kFallbackShifted;
      result.slot_inputs = shiftedSlotInputs();
    } else {
      result.status = MpcStatus::kFallbackStop;
      result.slot_inputs = shiftedSlotInputs();
    }
    ++fallbacks_;
    spdlog::debug("slot {}: MPC fell back to {} ({}, nlopt {}, max violation {:.3g}, {} evaluations)", k,
                  toString(result.status), toString(solved.status), solved.nlopt_code, result.max_violation,
                  solved.evaluations);
  }

  Pose s = problem.data().initial;
  result.node_states.push_back(s);
  size_t next_node = 1;
  for (size_t j = 0; j < result.slot_inputs.size(); ++j) {
    s = stepUnicycle(s, result.slot_inputs[j], options_.problem.ts_s);
    if (next_node < node_offsets_.size() && static_cast<int>(j) + 1 == node_offsets_[next_node]) {
      result.node_states.push_back(s);
      ++next_node;
    }
  }
  last_slot_inputs_ = result.slot_inputs;
  return result;
}

}  // namespace ugv
