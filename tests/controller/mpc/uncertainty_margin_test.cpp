#include "controller/mpc/uncertainty_margin.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace ugv {
namespace {

// sigma_x = 2 cm, sigma_y = 1 cm, uncorrelated.
Eigen::Matrix2d handCovariance() { return Eigen::Vector2d(4e-4, 1e-4).asDiagonal(); }

UncertaintyMarginOptions twoSigmas() {
  UncertaintyMarginOptions o;
  o.enabled = true;
  o.sigmas = 2.0;
  o.max_margin_m = 0.10;
  return o;
}

double margin(const Eigen::Matrix2d& p, Eigen::Vector2d estimate, Eigen::Vector2d obstacle, double keep_out,
              const UncertaintyMarginOptions& o = twoSigmas()) {
  return uncertaintyMargin(p, estimate, obstacle, keep_out, o);
}

TEST(UncertaintyMargin, KSigmaAlongTheObstacleDirection) {
  // Obstacle west of the estimate: u = (1, 0), sigma_u = 2 cm, 2 sigma = 4 cm.
  EXPECT_NEAR(margin(handCovariance(), {1.0, 0.0}, {0.0, 0.0}, 0.5), 0.04, 1e-15);
  // Obstacle north: u = (0, -1), sigma_u = 1 cm.
  EXPECT_NEAR(margin(handCovariance(), {1.0, 0.0}, {1.0, 1.0}, 0.5), 0.02, 1e-15);
  // Diagonal: u^T P u = (4e-4 + 1e-4) / 2, 2 sqrt(2.5e-4) = 3.162 cm.
  EXPECT_NEAR(margin(handCovariance(), {1.0, 1.0}, {0.0, 0.0}, 0.5), 2.0 * std::sqrt(2.5e-4), 1e-15);
}

TEST(UncertaintyMargin, CorrelationCounts) {
  // P = 1e-4 [2 1; 1 2]: along (1, 1)/sqrt 2 the variance is 3e-4, across it 1e-4.
  Eigen::Matrix2d p;
  p << 2e-4, 1e-4, 1e-4, 2e-4;
  EXPECT_NEAR(margin(p, {1.0, 1.0}, {0.0, 0.0}, 0.5), 2.0 * std::sqrt(3e-4), 1e-15);
  EXPECT_NEAR(margin(p, {1.0, -1.0}, {0.0, 0.0}, 0.5), 2.0 * std::sqrt(1e-4), 1e-15);
}

TEST(UncertaintyMargin, CappedAtMaxMargin) {
  // sigma_x = 10 cm: 2 sigma = 20 cm, capped at 10 cm.
  const Eigen::Matrix2d wide = Eigen::Vector2d(0.01, 0.01).asDiagonal();
  EXPECT_NEAR(margin(wide, {2.0, 0.0}, {0.0, 0.0}, 0.5), 0.10, 1e-15);
}

TEST(UncertaintyMargin, NeverPutsTheEstimateInsideTheDisc) {
  // 1 m from the centre, 0.97 m to keep: only 3 cm of room for the 4 cm margin.
  EXPECT_NEAR(margin(handCovariance(), {1.0, 0.0}, {0.0, 0.0}, 0.97), 0.03, 1e-15);
  // Already inside (or on the centre): no margin, the planner's retreat rule applies.
  EXPECT_EQ(margin(handCovariance(), {1.0, 0.0}, {0.0, 0.0}, 1.2), 0.0);
  EXPECT_EQ(margin(handCovariance(), {0.0, 0.0}, {0.0, 0.0}, 0.5), 0.0);
}

TEST(UncertaintyMargin, DisabledOrZeroSigmasAddsNothing) {
  UncertaintyMarginOptions off = twoSigmas();
  off.enabled = false;
  EXPECT_EQ(margin(handCovariance(), {1.0, 0.0}, {0.0, 0.0}, 0.5, off), 0.0);
  UncertaintyMarginOptions zero = twoSigmas();
  zero.sigmas = 0.0;
  EXPECT_EQ(margin(handCovariance(), {1.0, 0.0}, {0.0, 0.0}, 0.5, zero), 0.0);
}

TEST(UncertaintyMargin, InflatesEachObstacleByItsOwnMargin) {
  // Safety radius 0.5: obstacle 1 (radius 0.2, west, 1 m) keeps 0.7 m and
  // gets 4 cm; obstacle 2 (radius 0.1, north, 1 m) gets 2 cm. Nothing else changes.
  const std::vector<Obstacle> obstacles = {Obstacle{1, 0.0, 0.0, 0.3, 0.5, 0.2},
                                           Obstacle{2, 1.0, 1.0, 0.0, 0.0, 0.1}};
  const std::vector<Obstacle> inflated =
      inflateByUncertainty(obstacles, Pose{1.0, 0.0, 2.0}, handCovariance(), 0.5, twoSigmas());
  ASSERT_EQ(inflated.size(), 2u);
  EXPECT_NEAR(inflated[0].radius, 0.24, 1e-15);
  EXPECT_NEAR(inflated[1].radius, 0.12, 1e-15);
  EXPECT_EQ(inflated[0].id, 1);
  EXPECT_EQ(inflated[0].x, 0.0);
  EXPECT_EQ(inflated[0].heading, 0.3);
  EXPECT_EQ(inflated[0].speed, 0.5);
  EXPECT_EQ(inflated[1].y, 1.0);
}

}  // namespace
}  // namespace ugv
