#include "controller/mpc/mpc_planner.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "common/angles.hpp"
#include "common/obstacle_motion.hpp"
#include "common/unicycle.hpp"
#include "controller/mpc/problem_builder.hpp"

namespace ugv {

std::vector<int> shootingGridFrom(const std::vector<int>& pattern, int horizon_slots) {
  std::vector<int> grid;
  if (pattern.empty()) return grid;
  if (*std::min_element(pattern.begin(), pattern.end()) < 1) {
    throw std::invalid_argument("shootingGridFrom: every interval must be at least 1 slot");
  }
  for (int covered = 0; covered < horizon_slots; covered += grid.back()) {
    const int size = pattern[std::min(grid.size(), pattern.size() - 1)];
    grid.push_back(std::min(size, horizon_slots - covered));
  }
  return grid;
}

std::vector<int> defaultShootingGrid(int horizon_slots) { return shootingGridFrom({5, 5, 10, 20}, horizon_slots); }

std::vector<int> ownShootingGrid(const MpcOptions& options) {
  return options.problem.interval_slots.empty() ? defaultShootingGrid(options.problem.horizon_slots)
                                                : options.problem.interval_slots;
}

std::vector<int> plannedShootingGrid(const MpcOptions& options) {
  const PathGuideOptions& path = options.guidance.path;
  if (!path.enabled || path.interval_slots.empty()) return ownShootingGrid(options);
  return shootingGridFrom(path.interval_slots, options.problem.horizon_slots);
}

MpcPlanner::MpcPlanner(const MpcOptions& options, const ReferenceTrajectory& reference)
    : options_(options),
      reference_(reference),
      own_grid_(options.guidance.path.interval_slots_in_windows_only ? ownShootingGrid(options)
                                                                     : plannedShootingGrid(options)),
      guided_grid_(plannedShootingGrid(options)),
      route_(options.guidance.route, reference, options.problem.safety_radius, options.limits),
      detour_(options.guidance.detour, options.problem.safety_radius),
      path_(options.guidance.path, reference, options.problem.ts_s, options.problem.safety_radius, options.limits) {
  useGrid(own_grid_);
}

void MpcPlanner::useGrid(const std::vector<int>& grid) {
  if (grid == grid_) return;
  grid_ = grid;
  node_offsets_ = {0};
  for (int m : grid_) node_offsets_.push_back(node_offsets_.back() + m);
}

MpcProblemData MpcPlanner::buildProblem(Slot k, const Pose& estimate, const std::vector<Obstacle>& obstacles_now) {
  const MpcProblemOptions& problem = options_.problem;
  MpcProblemData data;
  data.ts_s = problem.ts_s;
  data.initial = Pose{estimate.x, estimate.y, wrapAngle(estimate.theta)};
  data.weights = problem.weights;
  data.limits = options_.limits;
  data.previous_input = last_slot_inputs_.empty() ? Input{} : last_slot_inputs_.front();
  // Stage 1: route first (when to be where), then the detour guide (the way
  // round what still blocks the route's targets), then the path guide (the
  // unicycle's own way, where it has one). The path guide looks at the route
  // of the slot before, so that its rollout starts where this slot does; it
  // is brought up to this slot first, as whether a window is in force picks
  // the grid.
  path_.update(k, data.initial, obstacles_now, route_.active(), [this] { return guideRollout(); });
  useGrid(path_.active() ? guided_grid_ : own_grid_);
  data.interval_slots = grid_;
  referenceAtNodes(reference_, k, problem.ts_s, node_offsets_, data.initial.theta, data.reference_states,
                   data.reference_inputs);
  const ShapingContext shaping{k, problem.ts_s, data.initial, obstacles_now, node_offsets_};
  route_.shape(shaping, data.reference_states);
  detour_.shape(shaping, data.reference_states);
  path_.shape(shaping, data.reference_states);
  path_.feedForward(shaping, data.reference_inputs);
  alignForParking(data.initial, data);
  data.obstacles = obstacleConstraints(estimate, obstacles_now, node_offsets_, problem, options_.limits);
  return data;
}

PathGuide::RolloutFn MpcPlanner::guideRollout() const {
  auto shadow = std::make_shared<MpcPlanner>(*this);
  const PathGuideOptions& path = options_.guidance.path;
  shadow->options_.guidance.path.enabled = false;
  shadow->path_ = PathGuide(shadow->options_.guidance.path, reference_, options_.problem.ts_s,
                            options_.problem.safety_radius, options_.limits);
  // Without a guide of its own the shadow keeps to own_grid_.
  shadow->own_grid_ = path.rollout_fine_grid ? guided_grid_ : ownShootingGrid(options_);
  shadow->useGrid(shadow->own_grid_);
  return [shadow, stride = path.rollout_stride_slots](Slot k, const Pose& start,
                                                      const std::vector<Obstacle>& obstacles_now, int slots,
                                                      const PathGuide::EnoughFn& enough) {
    return shadow->rollOut(k, start, obstacles_now, slots, stride, enough);
  };
}

Rollout MpcPlanner::rollOut(Slot k, const Pose& start, const std::vector<Obstacle>& obstacles_now, int slots,
                            int stride, const PathGuide::EnoughFn& enough) {
  Rollout rollout;
  Pose s = start;
  std::vector<Obstacle> obstacles(obstacles_now.size());
  for (int j = 0; j < slots;) {
    const double dt = static_cast<double>(j) * options_.problem.ts_s;
    for (size_t i = 0; i < obstacles.size(); ++i) obstacles[i] = predictObstacle(obstacles_now[i], dt);
    const MpcPlan plan = this->plan(k + j, s, obstacles, Deadline());
    // The plan's first `stride` inputs, open loop (noise-free, so the plan
    // made at k + j is what it predicts), then the next plan from there.
    const int applied = std::min({stride, slots - j, std::max(1, static_cast<int>(plan.slot_inputs.size()))});
    for (int a = 0; a < applied; ++a, ++j) {
      const Input u = a < static_cast<int>(plan.slot_inputs.size()) ? plan.slot_inputs[a] : Input{};
      s = stepUnicycle(s, u, options_.problem.ts_s);
      rollout.inputs.push_back(u);
      rollout.states.push_back(s);
      if (enough(j, s)) return rollout;
    }
    // The next plan's warm start and rate term shift from the last slot applied.
    const size_t drop = std::min(last_slot_inputs_.size() - std::min<size_t>(last_slot_inputs_.size(), 1),
                                 static_cast<size_t>(applied - 1));
    last_slot_inputs_.erase(last_slot_inputs_.begin(), last_slot_inputs_.begin() + drop);
  }
  return rollout;
}

void MpcPlanner::alignForParking(const Pose& estimate, MpcProblemData& data) {
  const MpcProblemOptions& o = options_.problem;
  const bool resting = std::all_of(data.reference_inputs.begin(), data.reference_inputs.end(),
                                   [](const Input& u) { return u.v == 0.0 && u.omega == 0.0; });
  const Pose& goal = data.reference_states.back();
  const double distance = std::hypot(goal.x - estimate.x, goal.y - estimate.y);
  if (o.park_align_on_m <= 0.0 || !resting || distance >= o.park_align_range_m) {
    park_aligning_ = false;
    return;
  }
  if (!park_aligning_) {
    park_aligning_ = distance > o.park_align_on_m && std::abs(data.previous_input.v) < o.park_align_max_speed_mps;
  } else if (distance < o.park_align_off_m) {
    park_aligning_ = false;
  }
  if (!park_aligning_) return;
  const double facing = std::atan2(goal.y - estimate.y, goal.x - estimate.x);
  const double forwards = wrapAngle(facing - estimate.theta);
  const double backwards = wrapAngle(facing + kPi - estimate.theta);
  const double heading = estimate.theta + (std::abs(forwards) <= std::abs(backwards) ? forwards : backwards);
  for (Pose& target : data.reference_states) target.theta = heading;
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

MpcPlan MpcPlanner::plan(Slot k, const Pose& estimate, const std::vector<Obstacle>& obstacles_now,
                         const Deadline& deadline) {
  const long replans_before = route_.replans();
  MpcProblemData data = buildProblem(k, estimate, obstacles_now);  // stages 1 and 2
  const MpcProblem unrelieved(data);                                // stage 3
  const BestCandidate warm_start =
      bestWarmStart(unrelieved, shiftedPlan(unrelieved, last_slot_inputs_, options_.warm_start), options_.warm_start);
  relieveHeadingWeights(data, warm_start.z, options_.problem.heading_relief_distance_m);
  const MpcProblem problem(std::move(data));
  const SlsqpResult solved = solveSlsqp(problem, warm_start.z, options_.solver, deadline);    // stage 4
  SelectedPlan selected = selectPlan(problem, solved, last_slot_inputs_, options_.fallback);  // stage 5

  MpcPlan result;
  result.status = selected.status;
  result.route = !route_.active() ? 0 : route_.replans() > replans_before ? 2 : 1;
  result.solver_status = solved.status;
  result.evaluations = solved.evaluations;
  result.obstacle_constraints = problem.numObstacleConstraints();
  result.max_violation = solved.max_violation;
  result.guide_events = path_.slotEvents();
  result.guide_work_ms = path_.slotWorkMs();
  result.guide_wait_ms = path_.slotWaitMs();
  result.cost = selected.cost;
  result.slot_inputs = std::move(selected.slot_inputs);
  for (Slot j = k; j < k + static_cast<Slot>(result.slot_inputs.size()); ++j) {
    if (const std::optional<Pose> on_path = path_.at(j)) result.path_window.push_back(*on_path);
  }
  if (selected.fallback()) {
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
