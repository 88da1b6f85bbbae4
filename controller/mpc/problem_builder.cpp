#include "controller/mpc/problem_builder.hpp"

#include <algorithm>
#include <cmath>

#include "common/angles.hpp"
#include "common/obstacle_motion.hpp"

namespace ugv {

void referenceAtNodes(const ReferenceTrajectory& reference, Slot k, double ts_s,
                      const std::vector<int>& node_offsets, double heading, std::vector<Pose>& states,
                      std::vector<Input>& inputs) {
  const int intervals = static_cast<int>(node_offsets.size()) - 1;
  states.clear();
  inputs.clear();
  double previous_heading = heading;
  double previous_raw = heading;
  for (int i = 0; i <= intervals; ++i) {
    const double t = static_cast<double>(k + node_offsets[i]) * ts_s;
    Pose r = reference.poseAt(t);
    const double raw = r.theta;
    r.theta = previous_heading + wrapAngle(raw - previous_raw);
    previous_heading = r.theta;
    previous_raw = raw;
    states.push_back(r);
    if (i < intervals) inputs.push_back(reference.inputAt(t));
  }
}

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

std::vector<NodeObstacleConstraint> obstacleConstraints(const Pose& estimate,
                                                        const std::vector<Obstacle>& obstacles_now,
                                                        const std::vector<int>& node_offsets,
                                                        const MpcProblemOptions& options,
                                                        const InputLimits& limits) {
  std::vector<NodeObstacleConstraint> kept;
  const int intervals = static_cast<int>(node_offsets.size()) - 1;
  for (const Obstacle& o : obstacles_now) {
    const double min_distance = options.safety_radius + o.radius;
    const double distance_now = std::hypot(o.x - estimate.x, o.y - estimate.y);
    for (int i = 1; i <= intervals; ++i) {
      const double t = node_offsets[i] * options.ts_s;
      const Obstacle predicted = predictObstacle(o, t);
      const double gap = std::hypot(predicted.x - estimate.x, predicted.y - estimate.y) - min_distance;
      if (gap > limits.max_speed * t + options.obstacle_prune_margin_m) continue;
      const double required =
          distance_now < min_distance
              ? std::min(min_distance, distance_now + 0.25 * reachableRetreat(estimate, o, t, limits))
              : min_distance;
      kept.push_back(NodeObstacleConstraint{i, predicted.x, predicted.y, required});
    }
  }
  return kept;
}

}  // namespace ugv
