// Constant-velocity obstacle motion, shared by the sensor (which moves the true
// obstacles) and the controller (which predicts them over its horizon).
#pragma once

#include <cmath>

#include "common/types.hpp"

namespace ugv {

/// The obstacle `dt_s` seconds after the state it was given in.
inline Obstacle predictObstacle(const Obstacle& o, double dt_s) {
  Obstacle moved = o;
  moved.x += dt_s * o.speed * std::cos(o.heading);
  moved.y += dt_s * o.speed * std::sin(o.heading);
  return moved;
}

}  // namespace ugv
