// Extended Kalman filter for the unicycle with beacon range/bearing updates
// (the paper's Sec. "Extended Kalman filter").
//
// State s = (x, y, theta). Prediction with the believed input u:
//   s'  = f(s, u)                       (common/unicycle.hpp, forward Euler)
//   P'  = A P A^T + B Q B^T,  A = df/ds,  B = df/dd,  Q = diag(sigma_v^2, sigma_w^2)
// Q is the covariance of the additive input disturbance d = (d_v, d_omega),
// which enters through B exactly as it does in the plant.
// Update with z = (r, alpha), h from common/beacon_model.hpp:
//   nu = z - h(s)   (bearing component wrapped to (-pi, pi])
//   S  = C P C^T + R,  K = P C^T S^-1,  s += K nu,  R = diag(sigma_r^2, sigma_a^2)
//   P  = (I - K C) P (I - K C)^T + K R K^T   (Joseph form: stays symmetric
//                                             positive semi-definite under
//                                             round-off, unlike (I - K C) P)
//
// Near the beacon h is not differentiable and dh/ds of the bearing grows as
// 1/r, so a linearised bearing update there would be both wrong and huge. The
// update is therefore gated on the predicted range r_hat:
//   r_hat >= min_bearing_range_m:               range and bearing (kFused)
//   min_range_m <= r_hat < min_bearing_range_m: range only (kRangeOnly)
//   r_hat < min_range_m:                        position fix (kPositionFix)
// where even the range's Jacobian, the unit vector towards the estimate, is
// meaningless. The position fix is linear in the state and has no
// singularity, at r = 0 or for a negative noisy range:
//   p_z = r (cos alpha, sin alpha),  C = [I 0],
//   R_p = sigma_r^2 a a^T + (r_b sigma_alpha)^2 b b^T
// with a the unit vector along alpha, b across it and r_b = max(|r|, r_hat) +
// 2 sigma_r a bound on the true range. Skipping the update there instead would
// freeze an estimate parked next to the beacon for good: nothing it reads
// could move it.
// Non-finite measurements, and any update that would produce a non-finite
// state, are rejected and leave the filter unchanged, so the filter never
// holds NaN.
//
// Innovation gate (off in the paper's EKF): an update whose normalised
// innovation squared nu^T S^-1 nu exceeds the chi-square quantile of
// outlier_gate_probability for its 1 or 2 degrees of freedom is rejected
// (kRejectedOutlier). Range noise of 0.1 m against a range of 0.3 m makes the
// compensator's roll-forward turn a 3-sigma range reading near the beacon
// into a bearing 6-7 sigma off, which moved the estimate 20-30 cm at once
// (point stabilisation, 2 seeds of 20). After max_consecutive_outliers
// rejections in a row the next update is fused whatever its innovation:
// readings that keep disagreeing mean the filter, not they, is wrong.
//
// theta of the estimate is kept wrapped to (-pi, pi], like the plant's.
//
// Value semantics: a small copyable value (pose, 3x3 covariance, options); the
// state estimator copies it to replay measurements. No clock, no I/O.
#pragma once

#include <array>
#include <cmath>

#include <Eigen/Core>

#include "common/types.hpp"

namespace ugv {

struct EkfOptions {
  /// Sampling time Delta T in seconds; must be > 0.
  double ts_s = 0.01;
  /// Initial estimate s_0.
  Pose initial_pose;
  /// Initial standard deviations of (x [m], y [m], theta [rad]); P_0 is their
  /// squares on the diagonal. Must be >= 0.
  std::array<double, 3> initial_std = {0.05, 0.05, 0.05};
  /// sigma_v of the speed disturbance assumed in Q, m/s; >= 0.
  double process_speed_std = 0.005;
  /// sigma_omega of the yaw-rate disturbance assumed in Q, rad/s; >= 0.
  double process_yaw_rate_std = 0.0349;
  /// Extra input noise proportional to the input itself: the std of d_v
  /// grows by this fraction of |v|, that of d_omega by this fraction of
  /// |omega|. The paper's EKF has none (0, 0), nor do the scenarios: a
  /// plan other than the believed one applied after a C->A loss or delay is
  /// modelled slot by slot instead (StateEstimatorOptions::
  /// actuation_lag_probabilities). For mismatch that grows with speed
  /// (slip, a plant unlike the model).
  std::array<double, 2> input_proportional_std = {0.0, 0.0};
  /// sigma_r of the range noise assumed in R, metres; must be > 0.
  double range_std = 0.1;
  /// sigma_alpha of the bearing noise assumed in R, radians; must be > 0.
  double bearing_std = 0.0349;
  /// Below this predicted range only the range is fused, metres.
  double min_bearing_range_m = 0.2;
  /// Below this predicted range the reading is fused as a position fix,
  /// metres; must be > 0 and <= min_bearing_range_m.
  double min_range_m = 0.02;
  /// Probability mass of a consistent innovation kept by the gate, in [0, 1);
  /// 0 = no gate. 0.999 rejects one consistent reading in a thousand.
  double outlier_gate_probability = 0.0;
  /// Gated rejections in a row after which the next update is fused; >= 0.
  int max_consecutive_outliers = 5;
};

/// The chi-square quantile of probability p (0 <= p < 1) for 1 or 2 degrees
/// of freedom: 2 dof -2 ln(1 - p); 1 dof z^2 with erfc(z / sqrt 2) = 1 - p.
double chiSquareQuantile(double p, int degrees_of_freedom);

enum class PredictStatus {
  kPredicted,         ///< state and covariance advanced one slot
  kRejectedNonFinite  ///< the input was not finite; filter unchanged
};

enum class UpdateStatus {
  kFused,              ///< range and bearing fused
  kRangeOnly,          ///< too close to the beacon for the bearing; range fused
  kPositionFix,        ///< at the beacon: fused as a position fix
  kRejectedNonFinite,  ///< measurement or result not finite; filter unchanged
  kRejectedOutlier     ///< innovation outside the gate; filter unchanged
};

class Ekf {
 public:
  /// Throws std::invalid_argument when an option violates its documented range
  /// or is not finite.
  explicit Ekf(const EkfOptions& options);

  /// Time update with the input believed applied during this slot; its
  /// uncertainty beyond the options' input noise, a variance per (v, omega),
  /// is added to Q (expected_input.hpp).
  PredictStatus predict(const Input& u, const Eigen::Vector2d& extra_input_variance = Eigen::Vector2d::Zero());

  /// Measurement update with a reading of the vehicle at the current slot.
  UpdateStatus update(const RangeBearing& z);

  const Pose& estimate() const { return estimate_; }
  const Eigen::Matrix3d& covariance() const { return covariance_; }

 private:
  EkfOptions options_;
  Pose estimate_;
  Eigen::Matrix3d covariance_;
  UpdateStatus fusePositionFix(const RangeBearing& z, double predicted_range);
  template <int M>
  UpdateStatus fuse(const Eigen::Matrix<double, M, 1>& nu, const Eigen::Matrix<double, M, 3>& c,
                    const Eigen::Matrix<double, M, M>& r, UpdateStatus fused);

  double gate_[2] = {HUGE_VAL, HUGE_VAL};  // NIS thresholds for 1 and 2 dof
  int consecutive_outliers_ = 0;

  Eigen::Matrix2d process_noise_;  // Q
};

}  // namespace ugv
