#include "controller/estimation/estimate_trust.hpp"

#include <cmath>
#include <stdexcept>

namespace ugv {

EstimateTrust::EstimateTrust(const EstimateTrustOptions& options) : options_(options) {
  if (options.min_fused_readings < 1) throw std::invalid_argument("EstimateTrustOptions: min_fused_readings must be >= 1");
  if (!(options.max_position_std_m > 0.0) || !std::isfinite(options.max_position_std_m)) {
    throw std::invalid_argument("EstimateTrustOptions: max_position_std_m must be > 0 and finite");
  }
}

bool EstimateTrust::observe(bool fused, const Eigen::Matrix3d& covariance) {
  if (trusted_) return true;
  if (fused) ++fused_;
  const double position_variance = covariance(0, 0) + covariance(1, 1);
  trusted_ = fused_ >= options_.min_fused_readings &&
             position_variance <= options_.max_position_std_m * options_.max_position_std_m;
  return trusted_;
}

}  // namespace ugv
