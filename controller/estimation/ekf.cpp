#include "controller/estimation/ekf.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/LU>

#include "common/validity.hpp"
#include "common/angles.hpp"
#include "common/unicycle.hpp"
#include "common/beacon_model.hpp"

namespace ugv {
namespace {

void validate(const EkfOptions& o) {
  // clang-format off
  const double values[] = {o.ts_s, o.initial_pose.x, o.initial_pose.y, o.initial_pose.theta,
                           o.initial_std[0], o.initial_std[1], o.initial_std[2],
                           o.process_speed_std, o.process_yaw_rate_std, o.range_std, o.bearing_std,
                           o.min_bearing_range_m, o.min_range_m, o.outlier_gate_probability};
  // clang-format on
  for (double v : values) {
    if (!std::isfinite(v)) throw std::invalid_argument("EkfOptions: all options must be finite");
  }
  if (o.ts_s <= 0.0) throw std::invalid_argument("EkfOptions: ts_s must be > 0");
  for (double s : o.initial_std) {
    if (s < 0.0) throw std::invalid_argument("EkfOptions: initial_std must be >= 0");
  }
  if (o.process_speed_std < 0.0 || o.process_yaw_rate_std < 0.0) {
    throw std::invalid_argument("EkfOptions: process noise std must be >= 0");
  }
  if (o.range_std <= 0.0 || o.bearing_std <= 0.0) {
    throw std::invalid_argument("EkfOptions: range_std and bearing_std must be > 0");
  }
  if (o.min_range_m <= 0.0 || o.min_bearing_range_m < o.min_range_m) {
    throw std::invalid_argument("EkfOptions: need 0 < min_range_m <= min_bearing_range_m");
  }
  if (o.outlier_gate_probability < 0.0 || o.outlier_gate_probability >= 1.0) {
    throw std::invalid_argument("EkfOptions: outlier_gate_probability must be in [0, 1)");
  }
  if (o.max_consecutive_outliers < 0) {
    throw std::invalid_argument("EkfOptions: max_consecutive_outliers must be >= 0");
  }
}

bool isFinite(const Pose& s) {
  return std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.theta);
}

enum class JosephResult { kApplied, kOutsideGate, kNonFinite };

// One Joseph-form update with an M-dimensional linearised measurement:
// innovation nu, Jacobian c (M x 3), noise covariance r (M x M). Leaves the
// outputs untouched when nu^T S^-1 nu > gate or the result is not finite.
template <int M>
JosephResult josephUpdate(const Eigen::Matrix<double, M, 1>& nu, const Eigen::Matrix<double, M, 3>& c,
                          const Eigen::Matrix<double, M, M>& r, double gate, Pose* estimate,
                          Eigen::Matrix3d* p) {
  const Eigen::Matrix<double, M, M> s = c * (*p) * c.transpose() + r;
  const Eigen::Matrix<double, M, M> s_inverse = s.inverse();
  if (nu.dot(s_inverse * nu) > gate) return JosephResult::kOutsideGate;
  const Eigen::Matrix<double, 3, M> k = (*p) * c.transpose() * s_inverse;
  const Eigen::Vector3d dx = k * nu;
  const Eigen::Matrix3d i_kc = Eigen::Matrix3d::Identity() - k * c;
  Eigen::Matrix3d p_new = i_kc * (*p) * i_kc.transpose() + k * r * k.transpose();
  p_new = 0.5 * (p_new + p_new.transpose());
  if (!dx.allFinite() || !p_new.allFinite()) return JosephResult::kNonFinite;
  estimate->x += dx(0);
  estimate->y += dx(1);
  estimate->theta = wrapAngle(estimate->theta + dx(2));
  *p = p_new;
  return JosephResult::kApplied;
}

}  // namespace

double chiSquareQuantile(double p, int degrees_of_freedom) {
  if (degrees_of_freedom == 2) return -2.0 * std::log1p(-p);
  // erfc(z / sqrt 2) falls monotonically from 1 at z = 0: bisect.
  double low = 0.0, high = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (low + high);
    (std::erfc(mid / std::sqrt(2.0)) > 1.0 - p ? low : high) = mid;
  }
  return low * low;
}

template <int M>
UpdateStatus Ekf::fuse(const Eigen::Matrix<double, M, 1>& nu, const Eigen::Matrix<double, M, 3>& c,
                       const Eigen::Matrix<double, M, M>& r, UpdateStatus fused) {
  const bool gated = consecutive_outliers_ < options_.max_consecutive_outliers;
  switch (josephUpdate<M>(nu, c, r, gated ? gate_[M - 1] : HUGE_VAL, &estimate_, &covariance_)) {
    case JosephResult::kApplied:
      consecutive_outliers_ = 0;
      return fused;
    case JosephResult::kOutsideGate:
      ++consecutive_outliers_;
      return UpdateStatus::kRejectedOutlier;
    case JosephResult::kNonFinite:
      break;
  }
  return UpdateStatus::kRejectedNonFinite;
}

Ekf::Ekf(const EkfOptions& options) : options_(options), estimate_(options.initial_pose) {
  validate(options_);
  estimate_.theta = wrapAngle(estimate_.theta);
  covariance_.setZero();
  for (int i = 0; i < 3; ++i) covariance_(i, i) = options_.initial_std[i] * options_.initial_std[i];
  process_noise_.setZero();
  process_noise_(0, 0) = options_.process_speed_std * options_.process_speed_std;
  process_noise_(1, 1) = options_.process_yaw_rate_std * options_.process_yaw_rate_std;
  if (options_.outlier_gate_probability > 0.0) {
    for (int dof = 1; dof <= 2; ++dof) gate_[dof - 1] = chiSquareQuantile(options_.outlier_gate_probability, dof);
  }
}

PredictStatus Ekf::predict(const Input& u, const Eigen::Vector2d& extra_input_variance) {
  if (!isFiniteInput(u) || !extra_input_variance.allFinite()) return PredictStatus::kRejectedNonFinite;
  const double ts = options_.ts_s;
  const Eigen::Matrix3d a = unicycleStateJacobian(estimate_, u, ts);
  const Eigen::Matrix<double, 3, 2> b = unicycleInputJacobian(estimate_, ts);
  Eigen::Matrix2d q = process_noise_;
  q(0, 0) += std::pow(options_.input_proportional_std[0] * u.v, 2);
  q(1, 1) += std::pow(options_.input_proportional_std[1] * u.omega, 2);
  q.diagonal() += extra_input_variance;
  covariance_ = a * covariance_ * a.transpose() + b * q * b.transpose();
  estimate_ = stepUnicycle(estimate_, u, ts);
  estimate_.theta = wrapAngle(estimate_.theta);
  return PredictStatus::kPredicted;
}

UpdateStatus Ekf::update(const RangeBearing& z) {
  if (!std::isfinite(z.range) || !std::isfinite(z.bearing) || !isFinite(estimate_)) {
    return UpdateStatus::kRejectedNonFinite;
  }
  const RangeBearing predicted = beaconRangeBearing(estimate_);
  if (predicted.range < options_.min_range_m) return fusePositionFix(z, predicted.range);

  const Eigen::Matrix<double, 2, 3> c = beaconJacobian(estimate_);
  const double var_r = options_.range_std * options_.range_std;
  if (predicted.range < options_.min_bearing_range_m) {
    const Eigen::Matrix<double, 1, 1> nu(z.range - predicted.range);
    const Eigen::Matrix<double, 1, 1> r(var_r);
    const Eigen::Matrix<double, 1, 3> c_range = c.topRows<1>();
    return fuse<1>(nu, c_range, r, UpdateStatus::kRangeOnly);
  }
  const Eigen::Vector2d nu(z.range - predicted.range, wrapAngle(z.bearing - predicted.bearing));
  const Eigen::Matrix2d r =
      Eigen::Vector2d(var_r, options_.bearing_std * options_.bearing_std).asDiagonal();
  return fuse<2>(nu, c, r, UpdateStatus::kFused);
}

UpdateStatus Ekf::fusePositionFix(const RangeBearing& z, double predicted_range) {
  const Eigen::Vector2d along(std::cos(z.bearing), std::sin(z.bearing));
  const Eigen::Vector2d across(-along.y(), along.x());
  // A negative range reads as the point mirrored through the beacon, which is
  // off by the range noise alone, like any other.
  const Eigen::Vector2d fix = z.range * along;
  // Off by the range noise along the ray and by r times the bearing noise
  // across it, r bounded by the larger of read and predicted range + 2 sigma_r.
  const double r_bound = std::max(std::abs(z.range), predicted_range) + 2.0 * options_.range_std;
  const Eigen::Matrix2d r = std::pow(options_.range_std, 2) * along * along.transpose() +
                            std::pow(r_bound * options_.bearing_std, 2) * across * across.transpose();
  Eigen::Matrix<double, 2, 3> c = Eigen::Matrix<double, 2, 3>::Zero();
  c(0, 0) = 1.0;
  c(1, 1) = 1.0;
  const Eigen::Vector2d nu(fix.x() - estimate_.x, fix.y() - estimate_.y);
  return fuse<2>(nu, c, r, UpdateStatus::kPositionFix);
}

}  // namespace ugv
