// EstimateTrust: trusted exactly when enough readings were fused and the
// position covariance is inside the bound, and for good once it is.
#include <gtest/gtest.h>

#include <stdexcept>

#include "controller/estimation/estimate_trust.hpp"

namespace ugv {
namespace {

Eigen::Matrix3d covariance(double var_x, double var_y) {
  Eigen::Matrix3d p = Eigen::Matrix3d::Zero();
  p(0, 0) = var_x;
  p(1, 1) = var_y;
  p(2, 2) = 10.0;  // the heading does not count
  return p;
}

TEST(EstimateTrust, NeedsBothTheReadingsAndTheCovarianceBound) {
  EstimateTrustOptions options;
  options.min_fused_readings = 3;
  options.max_position_std_m = 0.1;  // P_xx + P_yy <= 0.01
  EstimateTrust trust(options);
  EXPECT_FALSE(trust.observe(true, covariance(0.001, 0.001)));
  EXPECT_FALSE(trust.observe(false, covariance(0.001, 0.001)));  // no reading this slot
  EXPECT_FALSE(trust.observe(true, covariance(0.001, 0.001)));
  EXPECT_EQ(trust.fusedReadings(), 2);
  EXPECT_FALSE(trust.observe(true, covariance(0.006, 0.005)));  // 3 readings, but 0.011 > 0.01
  EXPECT_TRUE(trust.observe(true, covariance(0.005, 0.005)));   // 0.01: on the bound
  EXPECT_TRUE(trust.observe(false, covariance(1.0, 1.0)));      // trusted for good
}

TEST(EstimateTrust, RefusesOptionsOutsideTheirRanges) {
  EstimateTrustOptions options;
  options.min_fused_readings = 0;
  EXPECT_THROW(EstimateTrust{options}, std::invalid_argument);
  options.min_fused_readings = 1;
  options.max_position_std_m = 0.0;
  EXPECT_THROW(EstimateTrust{options}, std::invalid_argument);
}

}  // namespace
}  // namespace ugv
