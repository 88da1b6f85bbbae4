#include "controller/mpc/guidance/detour_guide.hpp"

#include <cmath>
#include <limits>

#include "common/angles.hpp"
#include "controller/mpc/guidance/segment_disc.hpp"

namespace ugv {


Pose DetourGuide::guide(const Pose& robot, const Pose& target, const std::vector<GuideDisc>& discs) {
  if (!options_.enabled) return target;
  const GuideDisc* blocking = nullptr;
  double nearest = std::numeric_limits<double>::infinity();
  for (const GuideDisc& d : discs) {
    const double robot_distance = std::hypot(robot.x - d.x, robot.y - d.y);
    if (robot_distance < d.radius) continue;  // inside already: the MPC's retreat rule applies
    const double entry = segmentEntryDistance(robot, target, d);
    if (entry < nearest) {
      nearest = entry;
      blocking = &d;
    }
  }
  if (!blocking) return target;

  const GuideDisc& d = *blocking;
  const double robot_angle = std::atan2(robot.y - d.y, robot.x - d.x);
  const double target_angle = std::atan2(target.y - d.y, target.x - d.x);
  const double distance = std::hypot(robot.x - d.x, robot.y - d.y);
  const double orbit = std::max(d.radius + options_.margin_m, distance);
  const double tangent = distance > d.radius + options_.margin_m
                             ? std::acos((d.radius + options_.margin_m) / distance)
                             : 0.0;
  const double lead = std::max(tangent, options_.lead_angle_rad);

  // Way round on each side, in radians of arc from robot to target.
  const double ccw_arc = std::fmod(target_angle - robot_angle + 4.0 * kPi, 2.0 * kPi);
  const double arc[2] = {2.0 * kPi - ccw_arc, ccw_arc};  // index 0: cw (-1), 1: ccw (+1)
  auto waypoint = [&](int side) {
    const double a = robot_angle + side * lead;
    return Pose{d.x + orbit * std::cos(a), d.y + orbit * std::sin(a), target.theta};
  };
  int side;
  const auto remembered = side_.find(d.id);
  if (remembered != side_.end() && used_this_slot_.count(d.id)) {
    side = remembered->second;  // decided for this slot by an earlier (farther) node
  } else if (remembered != side_.end()) {
    side = remembered->second;
    const double kept = arc[side > 0 ? 1 : 0], other = arc[side > 0 ? 0 : 1];
    if (other < kept - options_.switch_hysteresis_rad) side = -side;
  } else if (std::abs(arc[0] - arc[1]) > options_.tie_band_rad) {
    side = arc[1] < arc[0] ? +1 : -1;
  } else {
    // Target straight behind the disc: go the way the robot already faces.
    const Pose cw = waypoint(-1), ccw = waypoint(+1);
    const double cw_turn = std::abs(wrapAngle(std::atan2(cw.y - robot.y, cw.x - robot.x) - robot.theta));
    const double ccw_turn = std::abs(wrapAngle(std::atan2(ccw.y - robot.y, ccw.x - robot.x) - robot.theta));
    side = ccw_turn < cw_turn ? +1 : -1;
  }
  side_[d.id] = side;
  used_this_slot_[d.id] = true;
  return waypoint(side);
}

void DetourGuide::shape(const ShapingContext& context, std::vector<Pose>& node_targets) {
  for (int i = context.nodes() - 1; i >= 0; --i) {  // farthest first: it picks the side
    Pose& target = node_targets[i];
    const Pose aim = guide(context.robot, target, discsAtNode(context, i, safety_radius_));
    target.x = aim.x;
    target.y = aim.y;
  }
  endSlot();
}

void DetourGuide::endSlot() {
  for (auto it = side_.begin(); it != side_.end();) {
    it = used_this_slot_.count(it->first) ? std::next(it) : side_.erase(it);
  }
  used_this_slot_.clear();
}

}  // namespace ugv
