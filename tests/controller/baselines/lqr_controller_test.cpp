// The Riccati recursion against closed-form solutions, and the LQR controller's
// closed loop (noise-free) with and without dropouts.
#include <cmath>
#include <stdexcept>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "common/angles.hpp"
#include "common/unicycle.hpp"
#include "controller/baselines/lqr_controller.hpp"
#include "controller/baselines/lqr_gains.hpp"
#include "common/beacon_model.hpp"

namespace ugv {
namespace {

using Scalar = Eigen::Matrix<double, 1, 1>;

Scalar scalar(double v) { return Scalar::Constant(v); }

// The scalar DARE p = q + a^2 p - a^2 b^2 p^2 / (r + b^2 p), rearranged to
// b^2 p^2 + (r - q b^2 - a^2 r) p - q r = 0; its positive root.
double scalarDare(double a, double b, double q, double r) {
  const double c1 = r - q * b * b - a * a * r;
  return (-c1 + std::sqrt(c1 * c1 + 4.0 * b * b * q * r)) / (2.0 * b * b);
}

AlignedVector<Scalar> repeated(double v, int n) { return AlignedVector<Scalar>(n, scalar(v)); }

TEST(FiniteHorizonLqr, OneStepByHand) {
  // N = 1, a = b = q = r = 1, Q_N = 2: K = b Q_N a / (r + b^2 Q_N) = 2/3,
  // P_0 = q + a Q_N (a - b K) = 1 + 2/3.
  Scalar p0;
  const auto k = finiteHorizonLqr<1, 1>(repeated(1.0, 1), repeated(1.0, 1), scalar(1.0), scalar(1.0),
                                        scalar(2.0), &p0);
  ASSERT_EQ(k.size(), 1u);
  EXPECT_NEAR(k[0](0, 0), 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(p0(0, 0), 5.0 / 3.0, 1e-15);
}

TEST(FiniteHorizonLqr, LongHorizonConvergesToScalarDare) {
  // a = b = q = r = 1: p^2 - p - 1 = 0, p = golden ratio, K = p / (1 + p).
  const double golden = 0.5 * (1.0 + std::sqrt(5.0));
  Scalar p0;
  const auto k = finiteHorizonLqr<1, 1>(repeated(1.0, 200), repeated(1.0, 200), scalar(1.0), scalar(1.0),
                                        scalar(0.0), &p0);
  EXPECT_NEAR(p0(0, 0), golden, 1e-12);
  EXPECT_NEAR(k[0](0, 0), golden / (1.0 + golden), 1e-12);
  // An unstable plant: a = 1.2, b = 0.5, q = 2, r = 0.1.
  const double p = scalarDare(1.2, 0.5, 2.0, 0.1);
  const auto k2 = finiteHorizonLqr<1, 1>(repeated(1.2, 300), repeated(0.5, 300), scalar(2.0), scalar(0.1),
                                         scalar(0.0), &p0);
  EXPECT_NEAR(p0(0, 0), p, 1e-9);
  EXPECT_NEAR(k2[0](0, 0), 0.5 * p * 1.2 / (0.1 + 0.25 * p), 1e-9);
}

TEST(FiniteHorizonLqr, RejectsMismatchedSystem) {
  const auto solve = [](int n_a, int n_b, double b, double r) {
    return finiteHorizonLqr<1, 1>(repeated(1.0, n_a), repeated(b, n_b), scalar(1.0), scalar(r), scalar(1.0));
  };
  EXPECT_THROW(solve(2, 1, 1.0, 1.0), std::invalid_argument);  // N(A) != N(B)
  EXPECT_THROW(solve(1, 1, 0.0, 0.0), std::invalid_argument);  // R + B'PB = 0
}

TEST(FiniteHorizonLqr, UnicycleOnStraightLineMatchesDare) {
  // Reference along +x at 0.5 m/s, ts = 10 ms, the default weights. The speed
  // loop decouples from (y, theta): a scalar LQR with a = 1, b = ts.
  constexpr double ts = 0.01;
  const Pose r{0.0, 0.0, 0.0};
  const Input ur{0.5, 0.0};
  const int n = 3000;
  const AlignedVector<Eigen::Matrix3d> a(n, unicycleStateJacobian(r, ur, ts));
  const AlignedVector<Eigen::Matrix<double, 3, 2>> b(n, unicycleInputJacobian(r, ts));
  const LqrOptions o;
  const Eigen::Matrix3d q = Eigen::Vector3d(o.state_weights.data()).asDiagonal();
  const Eigen::Matrix2d rw = Eigen::Vector2d(o.input_weights.data()).asDiagonal();
  Eigen::Matrix3d p;
  const auto k = finiteHorizonLqr<3, 2>(a, b, q, rw, q, &p);

  const double px = scalarDare(1.0, ts, o.state_weights[0], o.input_weights[0]);
  EXPECT_NEAR(p(0, 0), px, 1e-6 * px);
  EXPECT_NEAR(k[0](0, 0), ts * px / (o.input_weights[0] + ts * ts * px), 1e-9);
  EXPECT_NEAR(k[0](0, 1), 0.0, 1e-12);
  EXPECT_NEAR(k[0](0, 2), 0.0, 1e-12);
  EXPECT_NEAR(k[0](1, 0), 0.0, 1e-12);
  EXPECT_GT(k[0](1, 1), 0.0);  // left of the line -> turn right (omega < 0)
  EXPECT_GT(k[0](1, 2), 0.0);

  // P_0 satisfies the DARE: P = Q + A'PA - A'PB (R + B'PB)^-1 B'PA.
  const Eigen::Matrix3d& am = a[0];
  const Eigen::Matrix<double, 3, 2>& bm = b[0];
  const Eigen::Matrix3d residual =
      q + am.transpose() * p * am -
      am.transpose() * p * bm * (rw + bm.transpose() * p * bm).inverse() * bm.transpose() * p * am - p;
  EXPECT_LT(residual.norm(), 1e-8 * p.norm());
}

// A circle of 1 km at 0.5 m/s: a straight line to within 20 cm over the 20 m
// the tests drive.
ReferenceTrajectory nearlyStraightLine() {
  ReferenceOptions r;
  r.kind = ReferenceKind::kCircle;
  r.radius_m = 1000.0;
  r.period_s = 2.0 * kPi * 1000.0 / 0.5;
  return ReferenceTrajectory(r);
}

LqrOptions options() { return LqrOptions{}; }  // the defaults: N = 100, tuned weights

// Runs the loop noise-free: the plant applies each sequence's first input; a
// reading of slot k - delay arrives at slot k when (k % period) == 0.
double finalError(int slots, int period, int delay) {
  const ReferenceTrajectory ref = nearlyStraightLine();
  const Pose start = ref.poseAt(0.0);
  const Pose initial{start.x - 0.1, start.y + 0.3, start.theta + 0.2};  // 0.3 m off, 11 deg
  LqrController lqr(options(), initial, ref);
  std::vector<Pose> truth{initial};
  for (Slot k = 0; k < slots; ++k) {
    std::optional<SensorReading> z;
    if (k >= delay && k % period == 0) z = SensorReading{k - delay, beaconRangeBearing(truth[k - delay]), {}};
    const ControlDecision d = lqr.step(k, z ? &*z : nullptr);
    truth.push_back(stepUnicycle(truth.back(), d.sequence.inputs.front(), 0.01));
  }
  const Pose r = ref.poseAt(slots * 0.01);
  return std::hypot(truth.back().x - r.x, truth.back().y - r.y) + std::abs(wrapAngle(truth.back().theta - r.theta));
}

// The tuned weights (R large against Q) close a 0.3 m offset slowly: about
// 1 cm is left after 20 s, under 1 mm after 40 s.
TEST(LqrController, ConvergesOnStraightLine) { EXPECT_LT(finalError(4000, 1, 0), 1e-3); }

TEST(LqrController, PredictorBridgesDelayAndLoss) {
  // One reading in ten, each 3 slots old: noise-free, the predictor is exact.
  EXPECT_LT(finalError(4000, 10, 3), 1e-3);
}

TEST(LqrController, OnTheReferenceSendsTheFeedForward) {
  ReferenceOptions circle;  // R = 5 m, 50 s: v = 2 pi 5 / 50, omega = 2 pi / 50
  const ReferenceTrajectory ref(circle);
  LqrController lqr(options(), ref.poseAt(0.0), ref);
  const SensorReading z{0, beaconRangeBearing(ref.poseAt(0.0)), {}};
  const ControlDecision d = lqr.step(0, &z);
  ASSERT_EQ(d.sequence.inputs.size(), 100u);
  ASSERT_EQ(d.predicted_path.size(), 101u);
  EXPECT_EQ(d.status_code, static_cast<int>(LqrStatus::kMeasured));
  EXPECT_EQ(lqr.gains().size(), 100u);  // one K_i per slot of the horizon
  EXPECT_NEAR(d.sequence.inputs[0].v, 2.0 * kPi * 5.0 / 50.0, 1e-9);
  EXPECT_NEAR(d.sequence.inputs[0].omega, 2.0 * kPi / 50.0, 1e-9);
  EXPECT_EQ(lqr.step(1, nullptr).status_code, static_cast<int>(LqrStatus::kPredicted));
}

TEST(LqrController, InputsStayWithinLimits) {
  ReferenceOptions circle;
  const ReferenceTrajectory ref(circle);
  LqrController lqr(options(), Pose{0.0, 0.0, 0.0}, ref);  // 5 m off the reference
  for (const Input& u : lqr.step(0, nullptr).sequence.inputs) {
    EXPECT_LE(std::abs(u.v), 1.0);
    EXPECT_LE(std::abs(u.omega), degToRad(140.0) + 1e-12);
  }
}

TEST(LqrController, RejectsNonPositiveInputWeight) {
  LqrOptions o = options();
  o.input_weights = {0.5, 0.0};
  EXPECT_THROW(LqrController(o, Pose{}, nearlyStraightLine()), std::invalid_argument);
}

}  // namespace
}  // namespace ugv
