#include "sensor/plant.hpp"

#include <cmath>
#include <stdexcept>

#include "common/angles.hpp"
#include "common/unicycle.hpp"

namespace ugv {
namespace {

void validate(const PlantOptions& o) {
  const bool finite = std::isfinite(o.ts_s) && std::isfinite(o.initial_pose.x) &&
                      std::isfinite(o.initial_pose.y) && std::isfinite(o.initial_pose.theta) &&
                      std::isfinite(o.input_speed_noise_std) &&
                      std::isfinite(o.input_yaw_rate_noise_std);
  if (!finite) throw std::invalid_argument("PlantOptions: all options must be finite");
  if (o.ts_s <= 0.0) throw std::invalid_argument("PlantOptions: ts_s must be > 0");
  if (o.input_speed_noise_std < 0.0 || o.input_yaw_rate_noise_std < 0.0) {
    throw std::invalid_argument("PlantOptions: noise std must be >= 0");
  }
}

}  // namespace

Plant::Plant(const PlantOptions& options, std::uint64_t run_seed)
    : options_(options), disturbance_(run_seed, "plant.disturbance"), pose_(options.initial_pose) {
  validate(options_);
  pose_.theta = wrapAngle(pose_.theta);
}

Input Plant::step(const Input& applied) {
  // Draw order is part of the stream contract: speed first, then yaw rate.
  const double d_v = disturbance_.gaussian(options_.input_speed_noise_std);
  const double d_omega = disturbance_.gaussian(options_.input_yaw_rate_noise_std);
  const Input disturbed{applied.v + d_v, applied.omega + d_omega};
  pose_ = stepUnicycle(pose_, disturbed, options_.ts_s);
  pose_.theta = wrapAngle(pose_.theta);
  ++slot_;
  return disturbed;
}

}  // namespace ugv
