#include "controller/baselines/pid_axis.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/angles.hpp"

namespace ugv {

PidAxis::PidAxis(const PidAxisOptions& options) : options_(options) {
  const PidGains& g = options_.gains;
  const auto valid = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!valid(g.kp) || !valid(g.ki) || !valid(g.kd) || !valid(options_.derivative_filter_s) ||
      !valid(options_.output_limit) || options_.output_limit == 0.0) {
    throw std::invalid_argument("PidAxisOptions: gains and filter must be finite and >= 0, output_limit > 0");
  }
}

double PidAxis::update(double error, double dt) {
  const PidGains& g = options_.gains;
  if (previous_error_) {
    const double change = options_.angular ? wrapAngle(error - *previous_error_) : error - *previous_error_;
    derivative_ += dt / (options_.derivative_filter_s + dt) * (change / dt - derivative_);
  }
  previous_error_ = error;

  const double limit = options_.output_limit;
  const double candidate = integral_ + error * dt;
  const double unclamped = g.kp * error + g.ki * candidate + g.kd * derivative_;
  const bool winding_up = std::abs(unclamped) > limit && unclamped * error > 0.0;
  if (!winding_up) integral_ = candidate;
  return std::clamp(g.kp * error + g.ki * integral_ + g.kd * derivative_, -limit, limit);
}

}  // namespace ugv
