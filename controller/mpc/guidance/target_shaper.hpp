// Target shaping, the MPC's first stage: where each shooting node should aim.
//
// The MPC tracks its reference within a 1 s horizon, which cannot see past
// an obstacle that stands in the way or a moving one that will close a gap.
// A target shaper moves the node targets' positions before the problem is
// built, so the solver sees an ordinary tracking cost; only the path guide,
// whose targets are a unicycle's own path, also sets their headings (and,
// apart from shape(), the intervals' reference inputs).
// The planner applies its shapers in a fixed order, each on the targets the
// previous one left: the route planner (route_planner.hpp: when to be where
// as things move), the detour guide (detour_guide.hpp: the way round an
// obstacle still in the way), then the path guide (path_guide.hpp: the
// unicycle's optimised way past the next obstacle, where it has one; it is
// brought up to the slot before the others shape, by the planner, which
// owns the rollout it needs). Each has an `enabled` switch in its options;
// a disabled shaper leaves the targets as they are.
#pragma once

#include <vector>

#include "common/types.hpp"

namespace ugv {

/// What a shaper knows of one slot: a short-lived view, valid during shape().
struct ShapingContext {
  Slot k;
  double ts_s;
  const Pose& robot;                        ///< the estimate, heading wrapped
  const std::vector<Obstacle>& obstacles;   ///< their states at slot k
  const std::vector<int>& node_offsets;     ///< slots from k to node i (K+1)

  /// Absolute time of node i, seconds.
  double nodeTime(int i) const { return static_cast<double>(k + node_offsets[i]) * ts_s; }
  /// Time from slot k to node i, seconds.
  double nodeLead(int i) const { return node_offsets[i] * ts_s; }
  int nodes() const { return static_cast<int>(node_offsets.size()); }
};

class TargetShaper {
 public:
  virtual ~TargetShaper() = default;
  /// Moves the positions of `node_targets` (one per node, node i at
  /// context.nodeTime(i)) and updates the shaper's memory of the slot.
  /// Called once per slot, in slot order.
  virtual void shape(const ShapingContext& context, std::vector<Pose>& node_targets) = 0;
};

}  // namespace ugv
