#include "controller/mpc/guidance/path_guide.hpp"

#include <algorithm>
#include <cmath>

#include <spdlog/spdlog.h>

#include "common/angles.hpp"
#include "common/obstacle_motion.hpp"

namespace ugv {

PathGuide::PathGuide(const PathGuideOptions& options, const ReferenceTrajectory& reference, double ts_s,
                     double safety_radius, const InputLimits& limits)
    : context_(std::make_shared<const Context>(Context{options, reference, ts_s, safety_radius, limits})),
      thread_(options.planner) {}

std::optional<Pose> PathGuide::at(Slot j) const {
  if (!path_ || j < path_->first || j >= path_->first + static_cast<Slot>(path_->states.size())) return std::nullopt;
  return path_->states[static_cast<size_t>(j - path_->first)];
}

bool PathGuide::obstaclesMoved(const Path& path, Slot k, const std::vector<Obstacle>& obstacles_now) const {
  if (obstacles_now.size() != path.obstacles.size()) return true;
  const double dt = static_cast<double>(k - path.planned_at) * context_->ts_s;
  for (const Obstacle& now : obstacles_now) {
    const auto then = std::find_if(path.obstacles.begin(), path.obstacles.end(),
                                   [&](const Obstacle& o) { return o.id == now.id; });
    if (then == path.obstacles.end()) return true;
    const Obstacle predicted = predictObstacle(*then, dt);
    if (std::hypot(predicted.x - now.x, predicted.y - now.y) > options().obstacle_change_m ||
        std::abs(then->radius - now.radius) > options().obstacle_change_m) {
      return true;
    }
  }
  return false;
}

const char* PathGuide::invalid(const Path& path, Slot k, const Pose& robot,
                               const std::vector<Obstacle>& obstacles_now) const {
  const Slot last = path.first + static_cast<Slot>(path.states.size()) - 1;
  if (k >= last) return "ended";
  if (k >= path.first) {
    const Pose& here = path.states[static_cast<size_t>(k - path.first)];
    if (std::hypot(here.x - robot.x, here.y - robot.y) > options().replan_deviation_m) return "left: the estimate strayed";
  }
  if (obstaclesMoved(path, k, obstacles_now)) return "left: the obstacles moved";
  return nullptr;
}

void PathGuide::update(Slot k, const Pose& robot, const std::vector<Obstacle>& obstacles_now, bool wanted,
                       const RolloutSnapshotFn& snapshot) {
  slot_events_ = 0;
  slot_work_ms_ = 0.0;
  slot_wait_ms_ = 0.0;
  if (!options().enabled) return;
  takeDue(k, robot, obstacles_now);
  if (path_) {
    if (const char* why = invalid(*path_, k, robot, obstacles_now)) {
      spdlog::debug("slot {}: path {}", k, why);
      path_.reset();
      next_check_ = k;
    }
  }
  if (path_ || !wanted || k < next_check_ || thread_.busy()) return;
  next_check_ = k + options().check_every_slots;
  ++counts_.asked;
  slot_events_ |= kGuideAsked;
  thread_.ask(k, [context = context_, k, robot, obstacles_now, rollout = snapshot()] {
    return look(*context, k, robot, obstacles_now, rollout);
  });
  takeDue(k, robot, obstacles_now);  // with latency_slots 0, this slot adopts it
}

void PathGuide::takeDue(Slot k, const Pose& robot, const std::vector<Obstacle>& obstacles_now) {
  std::optional<PlannerThread<Look>::Taken> taken = thread_.take(k);
  if (!taken) return;
  slot_work_ms_ = taken->work_ms;
  slot_wait_ms_ = taken->wait_ms;
  if (taken->late) {
    // Whatever it holds: a late look also moves the guide's next one.
    spdlog::debug("slot {}: path look of slot {} taken {} slots late", k, taken->asked_at, k - taken->due);
    ++counts_.late;
    slot_events_ |= kGuideLate;
  }
  settle(k, robot, obstacles_now, std::move(*taken));
}

void PathGuide::settle(Slot k, const Pose& robot, const std::vector<Obstacle>& obstacles_now,
                       PlannerThread<Look>::Taken taken) {
  Look& look = taken.result;
  switch (look.outcome) {
    case Look::Outcome::kNothing:
      return;
    case Look::Outcome::kLookAgain:
      next_check_ = taken.asked_at + look.look_again_in;
      return;
    case Look::Outcome::kInfeasible:
      ++counts_.infeasible;
      slot_events_ |= kGuideInfeasible;
      return;
    case Look::Outcome::kWindow:
      break;
  }
  if (const char* why = invalid(*look.path, k, robot, obstacles_now)) {
    spdlog::debug("slot {}: path window of slot {} dropped on adoption: {}", k, taken.asked_at, why);
    ++counts_.dropped;
    slot_events_ |= kGuideDropped;
    next_check_ = k;
    return;
  }
  counts_.adopted_late += taken.late ? 1 : 0;
  ++counts_.adopted;
  slot_events_ |= kGuideAdopted;
  path_ = std::move(look.path);
}

PathGuide::Look PathGuide::look(const Context& context, Slot k, const Pose& robot,
                                const std::vector<Obstacle>& obstacles_now, const RolloutFn& rollout) {
  const PathGuideOptions& options = context.options;
  const double ts_s = context.ts_s;
  const int horizon = std::max(1, static_cast<int>(std::lround(options.look_ahead_s / ts_s)));
  const int lead = static_cast<int>(std::lround(options.lead_s / ts_s));
  const int trail = static_cast<int>(std::lround(options.trail_s / ts_s));
  const int latency = options.planner.latency_slots;
  const auto off = [&](int j, const Pose& s) {
    const Pose ref = context.reference.poseAt(static_cast<double>(k + j) * ts_s);
    return std::hypot(s.x - ref.x, s.y - ref.y) > options.off_reference_m;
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
  Look result;
  if (leaves < 0) return result;  // on its reference all the way: nothing to plan
  // The window starts no sooner than the slot that will adopt it; until
  // then the robot goes the way the rollout went.
  const int first = std::max(latency, leaves - lead);
  if (!back && first > latency) {
    // The look-ahead ends before the rollout is back: a window cut there
    // would have to end where the unguided rollout is mid-detour. Look
    // again so that the window's start is adopted, with the whole look-ahead for it.
    spdlog::debug("slot {}: path window from {} runs past the look-ahead; looking again then", k, k + first);
    result.outcome = Look::Outcome::kLookAgain;
    result.look_again_in = first - latency;
    return result;
  }
  const int slots = static_cast<int>(r.states.size());
  // positions[j]: the rollout at slot k + j, j = 0 .. slots.
  std::vector<Pose> positions{robot};
  positions.insert(positions.end(), r.states.begin(), r.states.end());
  const int last = std::min(slots, last_off + trail);
  // At least two of the window's input blocks: one block has 2 variables
  // for the end state's 3 equalities (a window so short only comes from
  // one cut at its adoption slot).
  if (last - first <= options.window.block_slots) return result;

  PathWindowProblem problem;
  problem.ts_s = ts_s;
  problem.limits = context.limits;
  problem.start = positions[first];
  problem.end = positions[last];
  for (int j = first + 1; j <= last; ++j) {
    const double lead_s = static_cast<double>(j) * ts_s;
    problem.reference.push_back(context.reference.poseAt(static_cast<double>(k + j) * ts_s));
    std::vector<GuideDisc> discs;
    for (const Obstacle& o : obstacles_now) {
      const Obstacle predicted = predictObstacle(o, lead_s);
      discs.push_back(GuideDisc{o.id, predicted.x, predicted.y, context.safety_radius + o.radius});
    }
    problem.discs.push_back(std::move(discs));
    problem.initial.push_back(r.inputs[static_cast<size_t>(j - 1)]);
  }
  const PathWindowResult solved = solvePathWindow(problem, options.window);
  if (!solved.feasible || !(solved.cost_m <= solved.initial_cost_m)) {
    spdlog::info("slot {}: path window {}..{} dropped (worst violation {:.3g} m, cost {:.4f} against {:.4f})", k,
                 k + first, k + last, solved.worst_violation, solved.cost_m, solved.initial_cost_m);
    result.outcome = Look::Outcome::kInfeasible;
    return result;
  }
  Path path;
  path.first = k + first;
  path.planned_at = k;
  path.obstacles = obstacles_now;
  path.states.push_back(problem.start);
  path.states.insert(path.states.end(), solved.states.begin(), solved.states.end());
  path.inputs = solved.inputs;
  result.outcome = Look::Outcome::kWindow;
  result.path = std::move(path);
  spdlog::debug("slot {}: path window {}..{}: {:.4f} -> {:.4f} m summed ({} evaluations)", k, k + first, k + last,
                solved.initial_cost_m, solved.cost_m, solved.evaluations);
  return result;
}

void PathGuide::shape(const ShapingContext& context, std::vector<Pose>& node_targets) {
  if (!path_) return;
  for (int i = 0; i < context.nodes(); ++i) {
    const std::optional<Pose> p = at(context.k + context.node_offsets[i]);
    if (!p) continue;
    node_targets[i].x = p->x;
    node_targets[i].y = p->y;
    // The nearest turn to the path's heading keeps the targets unwrapped.
    if (options().feed_forward) node_targets[i].theta += wrapAngle(p->theta - node_targets[i].theta);
  }
}

void PathGuide::feedForward(const ShapingContext& context, std::vector<Input>& interval_inputs) const {
  if (!path_ || !options().feed_forward) return;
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
