// Obstacle discs as the guidance sees them, and where a straight segment
// first enters one: the geometry the detour guide (is the way to a target
// blocked?) and the route planner (how far can a target move towards its
// reference?) share.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "common/obstacle_motion.hpp"
#include "common/types.hpp"
#include "controller/mpc/guidance/target_shaper.hpp"

namespace ugv {

/// An obstacle disc as the guidance sees it: centre and inflated radius.
struct GuideDisc {
  std::int32_t id = 0;
  double x = 0.0;
  double y = 0.0;
  double radius = 0.0;  ///< safety radius + obstacle radius (+ any clearance)
};

/// The obstacles' discs at node i's time (predicted at constant velocity),
/// each of radius obstacle radius + `keep_out_m`.
inline std::vector<GuideDisc> discsAtNode(const ShapingContext& context, int i, double keep_out_m) {
  std::vector<GuideDisc> discs;
  for (const Obstacle& o : context.obstacles) {
    const Obstacle predicted = predictObstacle(o, context.nodeLead(i));
    discs.push_back(GuideDisc{o.id, predicted.x, predicted.y, keep_out_m + o.radius});
  }
  return discs;
}

/// Fraction of a segment inside a disc up to which it only touches it.
inline constexpr double kTouchTolerance = 1e-9;

/// Distance along the segment a->b at which it first enters the open disc d:
/// 0 when a lies inside it, infinity when the segment does not meet it or
/// only touches it (a segment from a point on the circle that leaves
/// outwards does not enter: the uncertainty margin puts the circle through
/// the robot whenever the robot is inside it, and every target would
/// otherwise count as blocked).
inline double segmentEntryDistance(const Pose& a, const Pose& b, const GuideDisc& d) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double fx = a.x - d.x, fy = a.y - d.y;
  const double len_sq = dx * dx + dy * dy;
  if (len_sq < 1e-12) return std::hypot(fx, fy) < d.radius ? 0.0 : std::numeric_limits<double>::infinity();
  const double bq = fx * dx + fy * dy;
  const double cq = fx * fx + fy * fy - d.radius * d.radius;
  const double disc = bq * bq - len_sq * cq;
  if (disc < 0.0) return std::numeric_limits<double>::infinity();
  const double t = (-bq - std::sqrt(disc)) / len_sq;
  const double t_exit = (-bq + std::sqrt(disc)) / len_sq;
  const double entry = std::max(t, 0.0), exit = std::min(t_exit, 1.0);
  if (exit - entry <= kTouchTolerance) return std::numeric_limits<double>::infinity();
  return entry * std::sqrt(len_sq);
}

}  // namespace ugv
