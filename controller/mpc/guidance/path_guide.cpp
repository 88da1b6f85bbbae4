#include "controller/mpc/guidance/path_guide.hpp"

#include <algorithm>
#include <cmath>

#include <spdlog/spdlog.h>

#include "common/angles.hpp"
#include "common/obstacle_motion.hpp"

namespace ugv {

PathGuide::PathGuide(const PathGuideOptions& options, const ReferenceTrajectory& reference, double ts_s,
                     double safety_radius, const InputLimits& limits)
    : options_(options), reference_(reference), ts_s_(ts_s), safety_radius_(safety_radius), limits_(limits) {}

std::optional<Pose> PathGuide::at(Slot j) const {
  if (!path_ || j < path_->first || j >= path_->first + static_cast<Slot>(path_->states.size())) return std::nullopt;
  return path_->states[static_cast<size_t>(j - path_->first)];
}

bool PathGuide::obstaclesMoved(Slot k, const std::vector<Obstacle>& obstacles_now) const {
  if (obstacles_now.size() != path_->obstacles.size()) return true;
  const double dt = static_cast<double>(k - path_->planned_at) * ts_s_;
  for (const Obstacle& now : obstacles_now) {
    const auto then = std::find_if(path_->obstacles.begin(), path_->obstacles.end(),
                                   [&](const Obstacle& o) { return o.id == now.id; });
    if (then == path_->obstacles.end()) return true;
    const Obstacle predicted = predictObstacle(*then, dt);
    if (std::hypot(predicted.x - now.x, predicted.y - now.y) > options_.obstacle_change_m ||
        std::abs(then->radius - now.radius) > options_.obstacle_change_m) {
      return true;
    }
  }
  return false;
}

void PathGuide::update(Slot k, const Pose& robot, const std::vector<Obstacle>& obstacles_now, bool wanted,
                       const RolloutFn& rollout) {
  if (!options_.enabled) return;
  if (path_) {
    const Slot last = path_->first + static_cast<Slot>(path_->states.size()) - 1;
    const std::optional<Pose> here = at(k);
    const bool strayed =
        here && std::hypot(here->x - robot.x, here->y - robot.y) > options_.replan_deviation_m;
    const bool moved = obstaclesMoved(k, obstacles_now);
    if (k >= last || strayed || moved) {
      spdlog::debug("slot {}: path {}", k,
                    k >= last ? "ended" : strayed ? "left: the estimate strayed" : "left: the obstacles moved");
      path_.reset();
      next_check_ = k;
    }
  }
  if (!path_ && wanted && k >= next_check_) plan(k, robot, obstacles_now, rollout);
}

void PathGuide::plan(Slot k, const Pose& robot, const std::vector<Obstacle>& obstacles_now,
                     const RolloutFn& rollout) {
  next_check_ = k + options_.check_every_slots;
  const int horizon = std::max(1, static_cast<int>(std::lround(options_.look_ahead_s / ts_s_)));
  const int lead = static_cast<int>(std::lround(options_.lead_s / ts_s_));
  const int trail = static_cast<int>(std::lround(options_.trail_s / ts_s_));
  const auto off = [&](int j, const Pose& s) {
    const Pose ref = reference_.poseAt(static_cast<double>(k + j) * ts_s_);
    return std::hypot(s.x - ref.x, s.y - ref.y) > options_.off_reference_m;
  };
  // The first span off the reference, from `leaves` to `last_off`; the
  // rollout stops once it has been back for trail_s.
  int leaves = off(0, robot) ? 0 : -1;
  int last_off = leaves;
  bool back = false;  // the rollout came back to its reference and stayed trail_s
  const Rollout r = rollout(k, robot, obstacles_now, horizon, [&](int j, const Pose& s) {
    if (off(j + 1, s)) {
      if (leaves < 0) leaves = j + 1;
      last_off = j + 1;
    }
    back = leaves >= 0 && j + 1 - last_off >= trail;
    return back;
  });
  if (leaves < 0) return;  // on its reference all the way: nothing to plan
  const int first = std::max(0, leaves - lead);
  if (!back && first > 0) {
    // The look-ahead ends before the rollout is back: a window cut there
    // would have to end where the unguided rollout is mid-detour. Look
    // again from the window's start, with the whole look-ahead for it.
    next_check_ = k + first;
    spdlog::debug("slot {}: path window from {} runs past the look-ahead; looking again then", k, k + first);
    return;
  }
  const int slots = static_cast<int>(r.states.size());
  // positions[j]: the rollout at slot k + j, j = 0 .. slots.
  std::vector<Pose> positions{robot};
  positions.insert(positions.end(), r.states.begin(), r.states.end());
  const int last = std::min(slots, last_off + trail);
  if (last - first < 2) return;

  PathWindowProblem problem;
  problem.ts_s = ts_s_;
  problem.limits = limits_;
  problem.start = positions[first];
  problem.end = positions[last];
  for (int j = first + 1; j <= last; ++j) {
    const double lead_s = static_cast<double>(j) * ts_s_;
    problem.reference.push_back(reference_.poseAt(static_cast<double>(k + j) * ts_s_));
    std::vector<GuideDisc> discs;
    for (const Obstacle& o : obstacles_now) {
      const Obstacle predicted = predictObstacle(o, lead_s);
      discs.push_back(GuideDisc{o.id, predicted.x, predicted.y, safety_radius_ + o.radius});
    }
    problem.discs.push_back(std::move(discs));
    problem.initial.push_back(r.inputs[static_cast<size_t>(j - 1)]);
  }
  const PathWindowResult solved = solvePathWindow(problem, options_.window);
  if (!solved.feasible || !(solved.cost_m <= solved.initial_cost_m)) {
    spdlog::info("slot {}: path window {}..{} dropped (worst violation {:.3g} m, cost {:.4f} against {:.4f})", k,
                 k + first, k + last, solved.worst_violation, solved.cost_m, solved.initial_cost_m);
    return;
  }
  Path path;
  path.first = k + first;
  path.planned_at = k;
  path.obstacles = obstacles_now;
  path.states.push_back(problem.start);
  path.states.insert(path.states.end(), solved.states.begin(), solved.states.end());
  path.inputs = solved.inputs;
  path_ = std::move(path);
  ++planned_;
  spdlog::debug("slot {}: path window {}..{}: {:.4f} -> {:.4f} m summed ({} evaluations)", k, k + first, k + last,
                solved.initial_cost_m, solved.cost_m, solved.evaluations);
}

void PathGuide::shape(const ShapingContext& context, std::vector<Pose>& node_targets) {
  if (!path_) return;
  for (int i = 0; i < context.nodes(); ++i) {
    const std::optional<Pose> p = at(context.k + context.node_offsets[i]);
    if (!p) continue;
    node_targets[i].x = p->x;
    node_targets[i].y = p->y;
    // The nearest turn to the path's heading keeps the targets unwrapped.
    if (options_.feed_forward) node_targets[i].theta += wrapAngle(p->theta - node_targets[i].theta);
  }
}

void PathGuide::feedForward(const ShapingContext& context, std::vector<Input>& interval_inputs) const {
  if (!path_ || !options_.feed_forward) return;
  const Slot end = path_->first + static_cast<Slot>(path_->inputs.size());
  for (int i = 0; i + 1 < context.nodes(); ++i) {
    const Slot from = context.k + context.node_offsets[i], to = context.k + context.node_offsets[i + 1];
    // Only intervals wholly inside the window: one that straddles its end
    // would blend the path's inputs with the reference's.
    if (from < path_->first || to > end) continue;
    Input sum{};
    for (Slot j = from; j < to; ++j) {
      sum.v += path_->inputs[static_cast<size_t>(j - path_->first)].v;
      sum.omega += path_->inputs[static_cast<size_t>(j - path_->first)].omega;
    }
    const int n = static_cast<int>(to - from);
    interval_inputs[i] = Input{sum.v / n, sum.omega / n};
  }
}

}  // namespace ugv
