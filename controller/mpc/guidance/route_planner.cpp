#include "controller/mpc/guidance/route_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/obstacle_motion.hpp"
#include "controller/mpc/guidance/segment_disc.hpp"

namespace ugv {

namespace {

struct Move {
  int dx, dy;
};

// Whole cells of a reach: a move of exactly `reach` cells stays allowed
// despite rounding.
int wholeCells(double reach) { return static_cast<int>(std::floor(reach + 1e-9)); }

// Every grid displacement within `reach` cells: the point robot's moves per step.
std::vector<Move> movesWithin(double reach) {
  std::vector<Move> moves;
  const int r = wholeCells(reach);
  for (int dx = -r; dx <= r; ++dx) {
    for (int dy = -r; dy <= r; ++dy) {
      if (dx * dx + dy * dy <= reach * reach + 1e-9) moves.push_back({dx, dy});
    }
  }
  return moves;
}

struct Disc {
  double x, y, radius;
};

}  // namespace

int RoutePlannerOptions::steps() const {
  return std::max(1, static_cast<int>(std::lround(look_ahead_s / step_s)));
}

long RoutePlannerOptions::gridSide(double max_speed) const {
  return 2L * wholeCells(reachCells(max_speed)) * (steps() + 1) + 1;
}

Pose Route::at(double t) const {
  if (points.empty()) return Pose{};
  const double s = (t - start_time_s) / step_s;
  if (s <= 0.0) return points.front();
  const size_t i = static_cast<size_t>(std::floor(s));
  if (i + 1 >= points.size()) return points.back();
  const double f = s - static_cast<double>(i);
  return Pose{points[i].x + f * (points[i + 1].x - points[i].x),
              points[i].y + f * (points[i + 1].y - points[i].y), 0.0};
}

RoutePlanner::RoutePlanner(const RoutePlannerOptions& options, const ReferenceTrajectory& reference,
                           double safety_radius, const InputLimits& limits)
    : options_(options), reference_(reference), safety_radius_(safety_radius), max_speed_(limits.max_speed) {
  // The constructing thread's grids are sized (and their pages touched)
  // here, so that the first plan, in the middle of a run, does not pay for it.
  if (options_.enabled) grids();
}

/// The dynamic programme's working memory (a megabyte and more at the
/// defaults), not the planner's state: plan() writes every cell before it
/// reads it. So it is the thread's, not the planner's. A copy of the
/// planner (the path guide's snapshot, taken on the slot loop, and the
/// rollout's copies of it on the planner thread) then copies no grids:
/// the first snapshot of a run used to copy and fault in the route's grids
/// on the slot loop, 3.3 ms, and missed a real-time slot. One set a thread
/// also spares the rollout's copies an allocation each.
struct RoutePlanner::Grids {
  std::vector<std::vector<float>> layers, within;
};

RoutePlanner::Grids& RoutePlanner::grids() const {
  thread_local Grids grids;
  const size_t cells = static_cast<size_t>(options_.gridSide(max_speed_)) * options_.gridSide(max_speed_);
  grids.layers.resize(options_.steps() + 1);
  for (std::vector<float>& layer : grids.layers) layer.resize(cells);
  // within[0] stays empty: within 0 cells is the previous layer itself.
  grids.within.resize(wholeCells(options_.reachCells(max_speed_)) + 1);
  for (size_t w = 1; w < grids.within.size(); ++w) grids.within[w].resize(cells);
  return grids;
}

const std::optional<Route>& RoutePlanner::update(Slot k, double t_s, const Pose& robot,
                                                 const std::vector<Obstacle>& obstacles_now) {
  if (!options_.enabled || !needed(t_s, robot, obstacles_now)) {
    route_.reset();
  } else if (!route_ || k - planned_at_ >= options_.replan_every_slots) {
    route_ = plan(t_s, robot, obstacles_now);
    planned_at_ = k;
    ++replans_;
  }
  return route_;
}

void RoutePlanner::shape(const ShapingContext& context, std::vector<Pose>& node_targets) {
  update(context.k, static_cast<double>(context.k) * context.ts_s, context.robot, context.obstacles);
  if (!route_) return;
  for (int i = 0; i < context.nodes(); ++i) {
    const Pose target =
        options_.pull_clearance_m < 0.0
            ? routeTarget(context.nodeTime(i), node_targets[i])
            : pulledTarget(route_->at(context.nodeTime(i)), node_targets[i],
                           discsAtNode(context, i, safety_radius_ + options_.pull_clearance_m));
    node_targets[i].x = target.x;
    node_targets[i].y = target.y;
  }
}

Pose pulledTarget(const Pose& route_point, const Pose& reference, const std::vector<GuideDisc>& discs) {
  const double length = std::hypot(reference.x - route_point.x, reference.y - route_point.y);
  double free = length;
  for (const GuideDisc& d : discs) free = std::min(free, segmentEntryDistance(route_point, reference, d));
  const double f = length > 0.0 ? free / length : 0.0;
  return Pose{route_point.x + f * (reference.x - route_point.x), route_point.y + f * (reference.y - route_point.y),
              reference.theta};
}

Pose RoutePlanner::routeTarget(double t, const Pose& reference) const {
  if (!route_) return reference;
  const Pose p = route_->at(t);
  const double deviation = std::hypot(p.x - reference.x, p.y - reference.y);
  // Blend in over deviation_m .. 2 deviation_m: a hard switch would make the
  // target jump by deviation_m as the route drifts across the threshold.
  const double w = std::clamp(deviation / options_.deviation_m - 1.0, 0.0, 1.0);
  return Pose{reference.x + w * (p.x - reference.x), reference.y + w * (p.y - reference.y), reference.theta};
}

double RoutePlanner::keepOutRadius(const Obstacle& o) const {
  return safety_radius_ + o.radius + options_.margin_m;
}

bool RoutePlanner::needed(double t_s, const Pose& robot, const std::vector<Obstacle>& obstacles_now) const {
  // A route plans timing: when to be where as things move. With a goal at
  // rest among static obstacles there is none to plan, and the detour
  // guide's tangent waypoints already lead the way round.
  const Input feed_forward = reference_.inputAt(t_s);
  const bool world_at_rest =
      feed_forward.v == 0.0 && feed_forward.omega == 0.0 &&
      std::all_of(obstacles_now.begin(), obstacles_now.end(), [](const Obstacle& o) { return o.speed == 0.0; });
  if (world_at_rest || !std::isfinite(robot.x) || !std::isfinite(robot.y)) return false;
  const Pose now = reference_.poseAt(t_s);
  if (std::hypot(robot.x - now.x, robot.y - now.y) > 2.0 * options_.deviation_m) return true;
  for (int n = 0; n <= options_.steps(); ++n) {
    const double dt = n * options_.step_s;
    const Pose r = reference_.poseAt(t_s + dt);
    for (const Obstacle& o : obstacles_now) {
      const Obstacle p = predictObstacle(o, dt);
      if (std::hypot(r.x - p.x, r.y - p.y) < keepOutRadius(o)) return true;
    }
  }
  return false;
}

Route RoutePlanner::plan(double t_s, const Pose& robot, const std::vector<Obstacle>& obstacles_now) {
  const double h = options_.grid_m;
  const double reach = options_.reachCells(max_speed_);
  const std::vector<Move> moves = movesWithin(reach);
  const int steps = options_.steps();
  const int pad = wholeCells(reach);
  // A border of `pad` unreachable cells around the reachable square lets
  // every move read its source without a bounds check, so the relaxation
  // runs as straight row loops.
  const int side = static_cast<int>(options_.gridSide(max_speed_));
  const int centre = pad * (steps + 1);
  const auto index = [side](int i, int j) { return static_cast<size_t>(i) * side + j; };
  const float inf = std::numeric_limits<float>::infinity();

  // Single precision: costs are sums of at most a few hundred metres, and
  // twice the cells per vector instruction make the relaxation twice as fast.
  // Every step's layer is kept, so the way back is found by looking for the
  // cheapest predecessor instead of storing it, which keeps the relaxation a
  // plain vectorisable minimum.
  Grids& grids = this->grids();
  std::vector<std::vector<float>>& layers = grids.layers;
  for (std::vector<float>& layer : layers) std::fill(layer.begin(), layer.end(), inf);
  layers[0][index(centre, centre)] = 0.0f;
  // within[w][i][j] (w >= 1): the least cost within w cells of (i, j) along
  // row i; within 0 cells it is the previous layer itself. Every cell read is
  // written first in the same step.
  std::vector<std::vector<float>>& within = grids.within;
  // Half-width of the move disc in the row a cells away, a = -pad .. pad.
  std::vector<int> row_half_width;
  for (int a = -pad; a <= pad; ++a) {
    row_half_width.push_back(static_cast<int>(std::floor(std::sqrt(reach * reach - a * a + 1e-9))));
  }

  for (int n = 1; n <= steps; ++n) {
    const double t = t_s + n * options_.step_s;
    const Pose r = reference_.poseAt(t);
    std::vector<Disc> discs;
    for (const Obstacle& o : obstacles_now) {
      const Obstacle p = predictObstacle(o, n * options_.step_s);
      discs.push_back({p.x, p.y, keepOutRadius(o)});
    }
    std::vector<float>& next = layers[n];
    const auto level = [&](int w) -> const std::vector<float>& { return w == 0 ? layers[n - 1] : within[w]; };
    const int lo = centre - pad * n, hi = centre + pad * n;  // cells reachable in n steps
    // The minimum over the move disc, split in two: first along each row,
    // within w cells for every half-width w the disc has (within[w], built
    // from within[w - 1] by one more cell each side), then across the rows
    // of the disc, each with its own half-width. About 2 pad + 1 + pad row
    // passes instead of one per move.
    for (int w = 1; w <= pad; ++w) {
      const int first = lo - (pad - w), last = hi + (pad - w);
      for (int i = lo - pad; i <= hi + pad; ++i) {
        const float* __restrict narrower = &level(w - 1)[index(i, 0)];
        float* __restrict wider = &within[w][index(i, 0)];
        for (int j = first; j <= last; ++j) wider[j] = std::min({narrower[j - 1], narrower[j], narrower[j + 1]});
      }
    }
    for (int a = -pad; a <= pad; ++a) {
      const std::vector<float>& source = level(row_half_width[a + pad]);
      for (int i = lo; i <= hi; ++i) {
        const float* __restrict from = &source[index(i - a, lo)];
        float* __restrict to = &next[index(i, lo)];
        for (int j = 0; j <= hi - lo; ++j) to[j] = std::min(to[j], from[j]);
      }
    }
    // Unreached cells stay infinite whatever is added, so the cost loops run
    // over whole rows without a branch; a disc adds its penalty to the run of
    // cells of a row that lies inside it.
    const double error_weight = options_.step_s + (n == steps ? options_.terminal_weight_s : 0.0);
    const auto penalty = static_cast<float>(options_.margin_penalty_m * options_.step_s);
    for (int i = lo; i <= hi; ++i) {
      const double x = robot.x + (i - centre) * h;
      const double dx_sq = (x - r.x) * (x - r.x);
      float* __restrict row = &next[index(i, lo)];
      for (int j = 0; j <= hi - lo; ++j) {
        const double dy = robot.y + (j + lo - centre) * h - r.y;
        row[j] += static_cast<float>(error_weight * std::sqrt(dx_sq + dy * dy));
      }
      for (const Disc& d : discs) {
        const double chord_sq = d.radius * d.radius - (x - d.x) * (x - d.x);
        if (chord_sq <= 0.0) continue;
        const double half_chord = std::sqrt(chord_sq);
        // Cells strictly inside: |y - d.y| < half_chord.
        const int first = std::max(lo, static_cast<int>(std::floor((d.y - half_chord - robot.y) / h)) + centre);
        const int last = std::min(hi, static_cast<int>(std::ceil((d.y + half_chord - robot.y) / h)) + centre);
        for (int j = first; j <= last; ++j) {
          const double y = robot.y + (j - centre) * h;
          if (std::abs(y - d.y) < half_chord) row[j - lo] += penalty;
        }
      }
    }
  }

  // Ties go to the first cell in scan order and the first move in move
  // order, which keeps the route reproducible.
  const std::vector<float>& last = layers[steps];
  const size_t end = static_cast<size_t>(std::min_element(last.begin(), last.end()) - last.begin());
  int i = static_cast<int>(end / side), j = static_cast<int>(end % side);
  Route route;
  route.start_time_s = t_s;
  route.step_s = options_.step_s;
  route.points.resize(steps + 1);
  for (int n = steps; n >= 1; --n) {
    route.points[n] = Pose{robot.x + (i - centre) * h, robot.y + (j - centre) * h, 0.0};
    const Move* best = &moves.front();
    for (const Move& m : moves) {
      if (layers[n - 1][index(i - m.dx, j - m.dy)] < layers[n - 1][index(i - best->dx, j - best->dy)]) best = &m;
    }
    i -= best->dx;
    j -= best->dy;
  }
  route.points[0] = Pose{robot.x, robot.y, 0.0};
  return route;
}

}  // namespace ugv
