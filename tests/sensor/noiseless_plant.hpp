// Test helper: plant options with the input disturbances off, so that a
// step can be checked against the Euler update worked by hand.
#pragma once

#include "sensor/plant.hpp"

namespace ugv {

inline PlantOptions noiselessPlantOptions() {
  PlantOptions options;
  options.input_speed_noise_std = 0.0;
  options.input_yaw_rate_noise_std = 0.0;
  return options;
}

}  // namespace ugv
