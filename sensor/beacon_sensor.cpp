#include "sensor/beacon_sensor.hpp"

#include <cmath>
#include <stdexcept>

#include "common/angles.hpp"

namespace ugv {

BeaconSensor::BeaconSensor(const BeaconSensorOptions& options, std::uint64_t run_seed)
    : options_(options), noise_(run_seed, "sensor.noise") {
  const bool valid = std::isfinite(options_.range_noise_std) &&
                     std::isfinite(options_.bearing_noise_std) && options_.range_noise_std >= 0.0 &&
                     options_.bearing_noise_std >= 0.0;
  if (!valid) throw std::invalid_argument("BeaconSensorOptions: noise std must be finite and >= 0");
}

RangeBearing BeaconSensor::measure(const Pose& pose) {
  const RangeBearing clean = beaconRangeBearing(pose);
  // Draw order is part of the stream contract: range first, then bearing.
  const double n_r = noise_.gaussian(options_.range_noise_std);
  const double n_alpha = noise_.gaussian(options_.bearing_noise_std);
  return RangeBearing{clean.range + n_r, wrapAngle(clean.bearing + n_alpha)};
}

}  // namespace ugv
