#include "controller/estimation/ekf.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "common/angles.hpp"
#include "common/unicycle.hpp"
#include "estimator_sim.hpp"

namespace ugv {
namespace {

Eigen::Vector3d vec(const Pose& s) { return Eigen::Vector3d(s.x, s.y, s.theta); }
Input straightAhead(Slot) { return Input{0.5, 0.0}; }
Pose pose(const Eigen::Vector3d& v) { return Pose{v(0), v(1), v(2)}; }

TEST(EkfJacobians, StateAndInputJacobiansMatchFiniteDifferences) {
  const Pose s{0.4, -1.2, 2.1};
  const Input u{0.8, -0.6};
  const double ts = 0.05, h = 1e-6;
  const Eigen::Matrix3d a = unicycleStateJacobian(s, u, ts);
  const Eigen::Matrix<double, 3, 2> b = unicycleInputJacobian(s, ts);
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(j);
    const Eigen::Vector3d fd =
        (vec(stepUnicycle(pose(vec(s) + e), u, ts)) - vec(stepUnicycle(pose(vec(s) - e), u, ts))) /
        (2 * h);
    EXPECT_TRUE(a.col(j).isApprox(fd, 1e-8)) << "column " << j;
  }
  const Input dv{u.v + h, u.omega}, dv_m{u.v - h, u.omega};
  const Input dw{u.v, u.omega + h}, dw_m{u.v, u.omega - h};
  EXPECT_TRUE(b.col(0).isApprox(
      (vec(stepUnicycle(s, dv, ts)) - vec(stepUnicycle(s, dv_m, ts))) / (2 * h), 1e-8));
  EXPECT_TRUE(b.col(1).isApprox(
      (vec(stepUnicycle(s, dw, ts)) - vec(stepUnicycle(s, dw_m, ts))) / (2 * h), 1e-8));
}

EkfOptions handOptions() {
  EkfOptions o;
  o.ts_s = 0.1;
  o.initial_pose = Pose{1.0, 0.0, 0.0};
  o.initial_std = {0.1, 0.1, 0.1};  // P0 = 0.01 I
  o.process_speed_std = 0.1;        // Q = diag(0.01, 0.04)
  o.process_yaw_rate_std = 0.2;
  o.range_std = 0.1;  // R = 0.01 I
  o.bearing_std = 0.1;
  return o;
}

TEST(Ekf, OnePredictByHand) {
  Ekf ekf(handOptions());
  EXPECT_EQ(ekf.predict(Input{1.0, 0.5}), PredictStatus::kPredicted);
  EXPECT_NEAR(ekf.estimate().x, 1.1, 1e-15);
  EXPECT_NEAR(ekf.estimate().y, 0.0, 1e-15);
  EXPECT_NEAR(ekf.estimate().theta, 0.05, 1e-15);
  // A = [1 0 0; 0 1 0.1; 0 0 1], B = [0.1 0; 0 0; 0 0.1]:
  // A P0 A^T = 0.01 [1 0 0; 0 1.01 0.1; 0 0.1 1], B Q B^T = diag(1e-4, 0, 4e-4).
  Eigen::Matrix3d expected;
  expected << 0.0101, 0, 0, 0, 0.0101, 0.001, 0, 0.001, 0.0104;
  EXPECT_TRUE(ekf.covariance().isApprox(expected, 1e-12)) << ekf.covariance();
}

TEST(Ekf, OneUpdateByHand) {
  Ekf ekf(handOptions());
  // At (1, 0): h = (1, 0), C = [1 0 0; 0 1 0], S = 0.02 I, K = [0.5 0; 0 0.5; 0 0].
  EXPECT_EQ(ekf.update(RangeBearing{1.2, 0.1}), UpdateStatus::kFused);
  EXPECT_NEAR(ekf.estimate().x, 1.1, 1e-15);
  EXPECT_NEAR(ekf.estimate().y, 0.05, 1e-15);
  EXPECT_NEAR(ekf.estimate().theta, 0.0, 1e-15);
  const Eigen::Matrix3d expected = Eigen::Vector3d(0.005, 0.005, 0.01).asDiagonal();
  EXPECT_TRUE(ekf.covariance().isApprox(expected, 1e-12)) << ekf.covariance();
}

TEST(Ekf, BearingInnovationIsWrapped) {
  EkfOptions o = handOptions();
  o.initial_pose = Pose{-1.0, 0.0, 0.0};  // predicted bearing +pi
  Ekf ekf(o);
  // z bearing -pi + 0.02 is 0.02 rad past +pi, not 2 pi away. C bearing row is
  // (0, -1, 0), so K gives dy = -0.5 * 0.02.
  EXPECT_EQ(ekf.update(RangeBearing{1.0, -kPi + 0.02}), UpdateStatus::kFused);
  EXPECT_NEAR(ekf.estimate().x, -1.0, 1e-15);
  EXPECT_NEAR(ekf.estimate().y, -0.01, 1e-15);
}

TEST(Ekf, RangeOnlyNearBeacon) {
  EkfOptions o = handOptions();
  o.initial_pose = Pose{0.1, 0.0, 0.0};  // below min_bearing_range_m = 0.2
  Ekf ekf(o);
  // Range row (1, 0, 0), S = 0.02, K = (0.5, 0, 0); the bearing is ignored.
  EXPECT_EQ(ekf.update(RangeBearing{0.2, 1.0}), UpdateStatus::kRangeOnly);
  EXPECT_NEAR(ekf.estimate().x, 0.15, 1e-15);
  EXPECT_EQ(ekf.estimate().y, 0.0);
  EXPECT_NEAR(ekf.covariance()(0, 0), 0.005, 1e-15);
  EXPECT_NEAR(ekf.covariance()(1, 1), 0.01, 1e-15);
}

// At the beacon (r_hat < min_range_m = 0.02) the reading (0.5, 0.5) is fused
// as the position fix 0.5 a, a = (cos 0.5, sin 0.5), b across it. R_p is
// 0.01 along a and (0.7 * 0.1)^2 = 0.0049 across (r_b = 0.5 + 2 * 0.1);
// P0 = 0.01 I, so K = 0.5 along a and 0.01 / 0.0149 across. From the beacon
// itself the innovation lies along a: the estimate moves to 0.25 a, the
// variance along a halves, across it falls to 0.01 * 0.0049 / 0.0149, and the
// heading is untouched.
TEST(Ekf, PositionFixAtTheBeaconByHand) {
  EkfOptions o = handOptions();
  o.initial_pose = Pose{0.0, 0.0, 0.0};
  Ekf ekf(o);
  EXPECT_EQ(ekf.update(RangeBearing{0.5, 0.5}), UpdateStatus::kPositionFix);
  const Eigen::Vector2d a(std::cos(0.5), std::sin(0.5));
  const Eigen::Vector2d b(-a.y(), a.x());
  EXPECT_NEAR(ekf.estimate().x, 0.25 * a.x(), 1e-15);
  EXPECT_NEAR(ekf.estimate().y, 0.25 * a.y(), 1e-15);
  EXPECT_EQ(ekf.estimate().theta, 0.0);
  const Eigen::Matrix2d p = ekf.covariance().topLeftCorner<2, 2>();
  EXPECT_NEAR(a.dot(p * a), 0.005, 1e-15);
  EXPECT_NEAR(b.dot(p * b), 0.01 * 0.0049 / 0.0149, 1e-15);
  EXPECT_NEAR(a.dot(p * b), 0.0, 1e-15);
  EXPECT_NEAR(ekf.covariance()(2, 2), 0.01, 1e-15);
}

// A negative noisy range reads as the point mirrored through the beacon; next
// to it, with a reading of (-0.2, 0.3), the estimate moves half-way to
// -0.2 (cos 0.3, sin 0.3), without NaN.
TEST(Ekf, PositionFixNextToTheBeaconTakesANegativeRangeLiterally) {
  EkfOptions o = handOptions();
  o.initial_pose = Pose{0.0, 0.0, 0.0};
  Ekf ekf(o);
  EXPECT_EQ(ekf.update(RangeBearing{-0.2, 0.3}), UpdateStatus::kPositionFix);
  EXPECT_NEAR(ekf.estimate().x, -0.1 * std::cos(0.3), 1e-15);
  EXPECT_NEAR(ekf.estimate().y, -0.1 * std::sin(0.3), 1e-15);
  EXPECT_TRUE(ekf.covariance().allFinite());
}

// An estimate parked 1.9 cm from the beacon while the robot stands 11 cm away
// on the other side used to skip every reading and stay there for good (a
// point run with N = 20, seed 4). Each reading now pulls it at least half-way.
TEST(Ekf, AnEstimateParkedAtTheBeaconIsNotFrozen) {
  EkfOptions o = handOptions();
  o.initial_pose = Pose{0.006, 0.018, 0.0};
  Ekf ekf(o);
  const Pose truth{-0.11, -0.01, 0.0};
  const double before = std::hypot(truth.x - ekf.estimate().x, truth.y - ekf.estimate().y);
  EXPECT_EQ(ekf.update(beaconRangeBearing(truth)), UpdateStatus::kPositionFix);
  const double after = std::hypot(truth.x - ekf.estimate().x, truth.y - ekf.estimate().y);
  EXPECT_LE(after, 0.5 * before + 1e-12);
}

TEST(Ekf, RejectsNonFiniteInputs) {
  Ekf ekf(handOptions());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ekf.update(RangeBearing{nan, 0.0}), UpdateStatus::kRejectedNonFinite);
  EXPECT_EQ(ekf.predict(Input{0.0, nan}), PredictStatus::kRejectedNonFinite);
  EXPECT_EQ(ekf.estimate().x, 1.0);
  EXPECT_TRUE(ekf.covariance().isApprox(0.01 * Eigen::Matrix3d::Identity()));
}

TEST(Ekf, RejectsInvalidOptions) {
  EkfOptions o;
  o.range_std = 0.0;
  EXPECT_THROW(Ekf{o}, std::invalid_argument);
  o = EkfOptions{};
  o.min_range_m = 0.5;  // above min_bearing_range_m
  EXPECT_THROW(Ekf{o}, std::invalid_argument);
}

TEST(Ekf, ConvergesFromWrongInitialPoseOnNoisyStraightLine) {
  const EkfOptions defaults;
  testing::TruthNoise noise{defaults.process_speed_std, defaults.process_yaw_rate_std,
                            defaults.range_std, defaults.bearing_std};
  const Pose truth0{2.0, 1.0, 0.3};
  const int slots = 2000;  // 20 s at 0.5 m/s
  const testing::TruthRun run =
      testing::simulateTruth(truth0, straightAhead, slots, defaults.ts_s, noise, 2024);

  EkfOptions o;
  o.initial_pose = Pose{2.5, 0.4, 0.0};  // 0.78 m and 0.3 rad off
  o.initial_std = {0.5, 0.5, 0.5};
  Ekf ekf(o);
  double sq_sum = 0.0;
  int counted = 0;
  for (int k = 0; k < slots; ++k) {
    EXPECT_EQ(ekf.update(run.measurements[k]), UpdateStatus::kFused);
    if (k >= slots - 500) {  // last 5 s
      const double ex = ekf.estimate().x - run.poses[k].x, ey = ekf.estimate().y - run.poses[k].y;
      sq_sum += ex * ex + ey * ey;
      ++counted;
    }
    ekf.predict(run.commanded[k]);
  }
  const double rms = std::sqrt(sq_sum / counted);
  EXPECT_LT(rms, 0.05) << "position RMS over the last 5 s";
  EXPECT_LT(std::abs(wrapAngle(ekf.estimate().theta - run.poses[slots].theta)), 0.05);
}

TEST(Ekf, NoNaNWhenTruthAndEstimatePassThroughBeacon) {
  const EkfOptions defaults;
  testing::TruthNoise noise{defaults.process_speed_std, defaults.process_yaw_rate_std,
                            defaults.range_std, defaults.bearing_std};
  const Pose truth0{-1.0, 0.0, 0.0};  // straight through the origin at t = 2 s
  const int slots = 400;
  const testing::TruthRun run =
      testing::simulateTruth(truth0, straightAhead, slots, defaults.ts_s, noise, 77);

  EkfOptions o;
  o.initial_pose = truth0;
  o.initial_std = {0.01, 0.01, 0.01};
  Ekf ekf(o);
  int near_beacon = 0;
  for (int k = 0; k < slots; ++k) {
    const UpdateStatus status = ekf.update(run.measurements[k]);
    EXPECT_NE(status, UpdateStatus::kRejectedNonFinite);
    near_beacon += status != UpdateStatus::kFused;
    ekf.predict(run.commanded[k]);
    ASSERT_TRUE(std::isfinite(ekf.estimate().x) && std::isfinite(ekf.estimate().y) &&
                std::isfinite(ekf.estimate().theta))
        << "slot " << k;
    ASSERT_TRUE(ekf.covariance().allFinite()) << "slot " << k;
  }
  EXPECT_GT(near_beacon, 0);  // the gate was exercised
  EXPECT_LT(
      std::hypot(ekf.estimate().x - run.poses[slots].x, ekf.estimate().y - run.poses[slots].y),
      0.2);
}

TEST(EkfGate, ChiSquareQuantiles) {
  EXPECT_NEAR(chiSquareQuantile(0.999, 2), -2.0 * std::log(0.001), 1e-12);  // 13.8155
  EXPECT_NEAR(chiSquareQuantile(0.95, 1), 1.959963984540054 * 1.959963984540054, 1e-9);
  EXPECT_NEAR(chiSquareQuantile(0.999, 1), 3.290526731491926 * 3.290526731491926, 1e-9);  // 10.828
}

// handOptions at (1, 0): S = 0.02 I (see OneUpdateByHand). A range innovation
// of 0.5 m has NIS 0.25 / 0.02 = 12.5, inside the 99.9 % gate of 13.82;
// 0.6 m has 18, outside it.
TEST(EkfGate, RejectsAnInnovationOutsideTheGateAndKeepsTheFilter) {
  EkfOptions o = handOptions();
  o.outlier_gate_probability = 0.999;
  Ekf outlier(o);
  EXPECT_EQ(outlier.update(RangeBearing{1.6, 0.0}), UpdateStatus::kRejectedOutlier);
  EXPECT_EQ(outlier.estimate().x, 1.0);
  EXPECT_TRUE(outlier.covariance().isApprox(0.01 * Eigen::Matrix3d::Identity(), 1e-15));
  Ekf inside(o);
  EXPECT_EQ(inside.update(RangeBearing{1.5, 0.0}), UpdateStatus::kFused);
  EXPECT_NEAR(inside.estimate().x, 1.25, 1e-15);
  o.outlier_gate_probability = 0.0;  // no gate: the paper's filter fuses it
  Ekf ungated(o);
  EXPECT_EQ(ungated.update(RangeBearing{1.6, 0.0}), UpdateStatus::kFused);
  EXPECT_NEAR(ungated.estimate().x, 1.3, 1e-15);
}

// Range only at r_hat = 0.1 (S = 0.02, 1 dof, gate 10.83): 0.45 m is inside
// (NIS 10.1), 0.5 m outside (12.5).
TEST(EkfGate, RangeOnlyUsesTheOneDegreeOfFreedomGate) {
  EkfOptions o = handOptions();
  o.initial_pose = Pose{0.1, 0.0, 0.0};
  o.outlier_gate_probability = 0.999;
  EXPECT_EQ(Ekf(o).update(RangeBearing{0.55, 0.0}), UpdateStatus::kRangeOnly);
  EXPECT_EQ(Ekf(o).update(RangeBearing{0.6, 0.0}), UpdateStatus::kRejectedOutlier);
}

// Readings that keep disagreeing mean the filter is wrong: after
// max_consecutive_outliers rejections in a row the next one is fused.
TEST(EkfGate, FusesAfterTooManyRejectionsInARow) {
  EkfOptions o = handOptions();
  o.outlier_gate_probability = 0.999;
  o.max_consecutive_outliers = 2;
  Ekf ekf(o);
  EXPECT_EQ(ekf.update(RangeBearing{1.6, 0.0}), UpdateStatus::kRejectedOutlier);
  EXPECT_EQ(ekf.update(RangeBearing{1.6, 0.0}), UpdateStatus::kRejectedOutlier);
  EXPECT_EQ(ekf.update(RangeBearing{1.6, 0.0}), UpdateStatus::kFused);
  EXPECT_NEAR(ekf.estimate().x, 1.3, 1e-15);
  // A fused reading resets the run: the next outlier is gated again (S is
  // now 0.015 along the range: 0.5 m has NIS 16.7).
  EXPECT_EQ(ekf.update(RangeBearing{1.8, 0.0}), UpdateStatus::kRejectedOutlier);
}

TEST(EkfGate, RejectsInvalidGateOptions) {
  EkfOptions o = handOptions();
  o.outlier_gate_probability = 1.0;
  EXPECT_THROW(Ekf{o}, std::invalid_argument);
  o.outlier_gate_probability = -0.1;
  EXPECT_THROW(Ekf{o}, std::invalid_argument);
  o.outlier_gate_probability = 0.999;
  o.max_consecutive_outliers = -1;
  EXPECT_THROW(Ekf{o}, std::invalid_argument);
}

}  // namespace
}  // namespace ugv
