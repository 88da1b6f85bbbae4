#include "controller/mpc/uncertainty_margin.hpp"

#include <algorithm>
#include <cmath>

namespace ugv {

double uncertaintyMargin(const Eigen::Matrix2d& position_covariance, const Eigen::Vector2d& estimate,
                         const Eigen::Vector2d& obstacle, double keep_out_m,
                         const UncertaintyMarginOptions& options) {
  if (!options.enabled) return 0.0;
  const Eigen::Vector2d away = estimate - obstacle;
  const double distance = away.norm();
  const double room = distance - keep_out_m;  // how far the estimate is outside the disc
  if (room <= 0.0) return 0.0;                // inside (or no direction at all): no margin
  const Eigen::Vector2d u = away / distance;
  const double sigma = std::sqrt(std::max(u.dot(position_covariance * u), 0.0));
  return std::min({options.max_margin_m, options.sigmas * sigma, room});
}

std::vector<Obstacle> inflateByUncertainty(const std::vector<Obstacle>& obstacles, const Pose& estimate,
                                           const Eigen::Matrix2d& position_covariance, double safety_radius_m,
                                           const UncertaintyMarginOptions& options) {
  std::vector<Obstacle> inflated = obstacles;
  const Eigen::Vector2d p(estimate.x, estimate.y);
  for (Obstacle& o : inflated) {
    o.radius += uncertaintyMargin(position_covariance, p, Eigen::Vector2d(o.x, o.y), safety_radius_m + o.radius,
                                  options);
  }
  return inflated;
}

}  // namespace ugv
