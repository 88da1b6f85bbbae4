// Detour guidance for the MPC's reference.
//
// A 1 s look-ahead cannot see past an obstacle that stands between the robot
// and its reference: the closest reachable point to a target straight behind
// a disc is on the disc's near side, so a plain MPC stops there (the
// point-stabilisation deadlock, and the same trap whenever the reference runs
// on behind an obstacle). The guide detects that the straight segment from
// the robot to a node's reference crosses an inflated obstacle disc and, for
// that node only, replaces the reference position by a waypoint on a circle
// just outside the disc, a fixed angle ahead of the robot around the disc on
// the chosen side. Tracking the waypoint makes the robot orbit the disc until
// the true reference is in sight again, when the waypoint gives way to it.
//
// The side (clockwise or counter-clockwise) is the one with the shorter way
// round; on a tie, the one closer to the robot's heading. Once chosen for an
// obstacle it is kept while that obstacle blocks, so the plan does not flip
// between sides from one slot to the next. Within a slot the side is settled
// by the first query for that obstacle; callers should ask for the farthest
// node first, since its target says best where the way leads.
//
// As a TargetShaper it guides every node's target around the obstacles'
// predicted discs (safety radius + obstacle radius at the node's time),
// farthest node first, then forgets the sides no longer used.
//
// Owns the remembered sides; copyable.
#pragma once

#include <map>
#include <vector>

#include "common/types.hpp"
#include "controller/mpc/guidance/segment_disc.hpp"
#include "controller/mpc/guidance/target_shaper.hpp"

namespace ugv {

struct DetourGuideOptions {
  /// Turn guidance on. Off reproduces a plain tracking MPC.
  bool enabled = true;
  /// Waypoint circle radius beyond the inflated disc, metres.
  double margin_m = 0.08;
  /// How far ahead around the disc the waypoint leads, radians.
  double lead_angle_rad = 1.0471975511965976;  // 60 deg
  /// A side is switched only if the other way round is shorter by this
  /// much (radians of arc): a target inside or just behind the disc moves
  /// from one side of the robot's line to the other many times.
  double switch_hysteresis_rad = 1.5;
  /// Ways round that differ by less than this (radians of arc) count as a tie.
  double tie_band_rad = 0.2;
};

class DetourGuide final : public TargetShaper {
 public:
  /// Discs are inflated by `safety_radius` (metres, robot radius included).
  explicit DetourGuide(const DetourGuideOptions& options = {}, double safety_radius = 0.54)
      : options_(options), safety_radius_(safety_radius) {}

  void shape(const ShapingContext& context, std::vector<Pose>& node_targets) override;

  /// The position the robot at `robot` should aim for instead of `target`
  /// given `discs`; `target` itself when nothing blocks the way.
  Pose guide(const Pose& robot, const Pose& target, const std::vector<GuideDisc>& discs);

  /// Forgets obstacles that did not block anything since the last call.
  void endSlot();

 private:
  DetourGuideOptions options_;
  double safety_radius_;
  std::map<std::int32_t, int> side_;          ///< obstacle id -> +1 ccw, -1 cw
  std::map<std::int32_t, bool> used_this_slot_;  ///< obstacles whose side is settled this slot
};

}  // namespace ugv
