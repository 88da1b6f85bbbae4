#include "sensor/obstacle_field.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "common/obstacle_motion.hpp"

namespace ugv {

ObstacleField::ObstacleField(std::vector<Obstacle> initial, double ts_s)
    : initial_(std::move(initial)), ts_s_(ts_s) {
  if (!std::isfinite(ts_s_) || ts_s_ <= 0.0) {
    throw std::invalid_argument("ObstacleField: ts_s must be finite and > 0");
  }
  for (const Obstacle& o : initial_) {
    const bool finite = std::isfinite(o.x) && std::isfinite(o.y) && std::isfinite(o.heading) &&
                        std::isfinite(o.speed) && std::isfinite(o.radius);
    if (!finite || o.speed < 0.0 || o.radius <= 0.0) {
      throw std::invalid_argument("ObstacleField: obstacle " + std::to_string(o.id) +
                                  " needs finite values, speed >= 0 and radius > 0");
    }
  }
}

std::vector<Obstacle> ObstacleField::at(Slot k) const {
  const double t = static_cast<double>(k) * ts_s_;
  std::vector<Obstacle> moved;
  moved.reserve(initial_.size());
  for (const Obstacle& o : initial_) moved.push_back(predictObstacle(o, t));
  return moved;
}

}  // namespace ugv
