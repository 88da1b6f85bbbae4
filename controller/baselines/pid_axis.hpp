// One PID loop with the two things a sampled loop on raw, saturating signals
// needs beyond the textbook formula:
//   - a first-order low-pass on the derivative (time constant
//     derivative_filter_s): the raw beacon positions carry decimetres of
//     noise, and their slot-to-slot difference divided by 10 ms would swamp
//     the output;
//   - clamping anti-windup (conditional integration): the error is not
//     integrated while the output is saturated and the error would drive it
//     further into saturation, so the integral cannot wind up during a long
//     saturation (a start far from the reference, a dropout burst) and then
//     overshoot.
// Output: u = clamp(kp e + ki I + kd D, -output_limit, output_limit), with
//   I += e dt                                   (unless held by the anti-windup)
//   D += (dt / (tau + dt)) ((e - e_prev) / dt - D)   (D = 0 at the first update)
// For an angular error the difference e - e_prev is wrapped to (-pi, pi], so
// crossing +-pi is not a jump.
//
// Value semantics: copyable; no clock.
#pragma once

#include <optional>

namespace ugv {

struct PidGains {
  double kp = 0.0;  ///< per unit of error
  double ki = 0.0;  ///< per unit of error-second
  double kd = 0.0;  ///< per unit of error per second
};

struct PidAxisOptions {
  PidGains gains;
  /// |u| is clamped to this; must be > 0.
  double output_limit = 1.0;
  /// Derivative low-pass time constant tau, seconds; >= 0 (0 = unfiltered).
  double derivative_filter_s = 0.0;
  /// Wrap error differences to (-pi, pi] (for heading errors).
  bool angular = false;
};

class PidAxis {
 public:
  /// Throws std::invalid_argument for a negative or non-finite option or
  /// output_limit <= 0.
  explicit PidAxis(const PidAxisOptions& options);

  /// The output for error e, dt seconds after the previous update (dt > 0;
  /// its value is irrelevant at the first update).
  double update(double error, double dt);

  /// The integral of the error so far (what the anti-windup holds).
  double integral() const { return integral_; }

 private:
  PidAxisOptions options_;
  double integral_ = 0.0;
  double derivative_ = 0.0;
  std::optional<double> previous_error_;
};

}  // namespace ugv
