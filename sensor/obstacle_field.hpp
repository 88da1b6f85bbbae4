// The true obstacles of a scenario, moving at constant heading and speed.
//
// Each obstacle's state at slot k is computed in closed form from its state at
// slot 0, predictObstacle(o, k * ts), rather than by stepping, so no error
// accumulates over a long run and any slot can be queried in any order.
// Static obstacles are those with speed 0.
//
// Value semantics: owns a copy of the initial obstacles; immutable after
// construction.
#pragma once

#include <vector>

#include "common/types.hpp"

namespace ugv {

class ObstacleField {
 public:
  /// `initial` gives every obstacle at slot 0. Throws std::invalid_argument if
  /// ts_s <= 0, an obstacle has speed < 0 or radius <= 0, or a value is not
  /// finite.
  explicit ObstacleField(std::vector<Obstacle> initial, double ts_s);

  /// All obstacles at slot k, in the order given at construction. Any k is
  /// allowed (negative k extrapolates backwards).
  std::vector<Obstacle> at(Slot k) const;

 private:
  std::vector<Obstacle> initial_;
  double ts_s_;
};

}  // namespace ugv
