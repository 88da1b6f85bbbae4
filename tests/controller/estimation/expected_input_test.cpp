// The believed input under the C->A link's lottery (expected_input.hpp): the
// probabilities by hand, the mean and spread by hand, and the estimator
// predicting with them.
#include "controller/estimation/expected_input.hpp"

#include <cmath>
#include <cstdio>
#include <numeric>
#include <utility>
#include <stdexcept>

#include <gtest/gtest.h>
#include <Eigen/LU>

#include "common/angles.hpp"
#include "common/beacon_model.hpp"
#include "common/random_streams.hpp"
#include "common/unicycle.hpp"
#include "controller/estimation/ekf.hpp"
#include "controller/estimation/state_estimator.hpp"

namespace ugv {
namespace {

TEST(ActuationLagProbabilities, ByHand) {
  // No loss, delay 0 or 1: a_0 = 1/2, a_1 = 1, so w = (1/2, 1/2, 0).
  const std::vector<double> lossless = actuationLagProbabilities(0.0, 1, 3);
  ASSERT_EQ(lossless.size(), 3u);
  EXPECT_DOUBLE_EQ(lossless[0], 0.5);
  EXPECT_DOUBLE_EQ(lossless[1], 0.5);
  EXPECT_DOUBLE_EQ(lossless[2], 0.0);
  // p = 0.1, D = 1: a = (0.45, 0.9, 0.9); w_0 = 0.45, w_1 = 0.9 * 0.55 =
  // 0.495, w_2 = 0.9 * 0.55 * 0.1 = 0.0495, and the 0.0055 of older plans
  // goes to the last.
  const std::vector<double> lossy = actuationLagProbabilities(0.1, 1, 3);
  EXPECT_NEAR(lossy[0], 0.45, 1e-15);
  EXPECT_NEAR(lossy[1], 0.495, 1e-15);
  EXPECT_NEAR(lossy[2], 0.0495 + 0.0055, 1e-15);
  EXPECT_NEAR(std::accumulate(lossy.begin(), lossy.end(), 0.0), 1.0, 1e-15);
  // No delay and no loss: always this slot's plan.
  const std::vector<double> ideal = actuationLagProbabilities(0.0, 0, 2);
  EXPECT_DOUBLE_EQ(ideal[0], 1.0);
  EXPECT_DOUBLE_EQ(ideal[1], 0.0);
  // D = 3: a_0 = 1/4, a_1 = 1/2, so w_1 = 1/2 * 3/4 = 3/8.
  EXPECT_DOUBLE_EQ(actuationLagProbabilities(0.0, 3, 4)[1], 0.375);
}

TEST(ExpectedInput, MeanAndSpreadByHand) {
  const ExpectedInput e = expectedInput({0.5, 0.5}, {Input{1.0, 0.0}, Input{0.0, 2.0}});
  EXPECT_DOUBLE_EQ(e.mean.v, 0.5);
  EXPECT_DOUBLE_EQ(e.mean.omega, 1.0);
  EXPECT_DOUBLE_EQ(e.variance(0), 0.25);
  EXPECT_DOUBLE_EQ(e.variance(1), 1.0);
  const ExpectedInput agreed = expectedInput({0.3, 0.7}, {Input{0.4, -1.0}, Input{0.4, -1.0}});
  EXPECT_DOUBLE_EQ(agreed.mean.v, 0.4);
  EXPECT_DOUBLE_EQ(agreed.variance(0), 0.0);
  EXPECT_DOUBLE_EQ(agreed.variance(1), 0.0);
}

ControlSequence constantPlan(Slot k, Input u, int length = 10) {
  ControlSequence p;
  p.generation_slot = k;
  p.inputs.assign(static_cast<std::size_t>(length), u);
  return p;
}

TEST(StateEstimatorExpectedActuation, PredictsWithTheMeanOfThePlansTheActuatorMayHold) {
  StateEstimatorOptions o;
  o.actuation_lag_probabilities = {0.5, 0.5};
  StateEstimator est(o);
  Ekf reference(o.ekf);
  // Slot 0: the actuator holds plan 0 or, half the time, nothing (a stop).
  const Input a{0.8, 1.0}, b{0.2, -1.0};
  ASSERT_EQ(est.commitPlan(0, constantPlan(0, a)), PlanStatus::kCommitted);
  reference.predict(Input{0.4, 0.5}, Eigen::Vector2d(0.16, 0.25));
  EXPECT_DOUBLE_EQ(est.estimate().x, reference.estimate().x);
  EXPECT_DOUBLE_EQ(est.estimate().theta, reference.estimate().theta);
  EXPECT_TRUE(est.covariance().isApprox(reference.covariance(), 1e-14));
  // Slot 1: plan 1's first element or plan 0's second.
  ASSERT_EQ(est.commitPlan(1, constantPlan(1, b)), PlanStatus::kCommitted);
  reference.predict(Input{0.5, 0.0}, Eigen::Vector2d(0.09, 1.0));
  EXPECT_DOUBLE_EQ(est.estimate().x, reference.estimate().x);
  EXPECT_DOUBLE_EQ(est.estimate().y, reference.estimate().y);
  EXPECT_DOUBLE_EQ(est.estimate().theta, reference.estimate().theta);
  EXPECT_TRUE(est.covariance().isApprox(reference.covariance(), 1e-14));
}

TEST(StateEstimatorExpectedActuation, AgreeingPlansAreBelievedExactly) {
  StateEstimatorOptions o;
  o.actuation_lag_probabilities = {0.5, 0.5};
  StateEstimator est(o);
  const Input u{0.6, 0.3};
  ASSERT_EQ(est.commitPlan(0, constantPlan(0, u)), PlanStatus::kCommitted);
  // From slot 1 on both candidates are u: the step is the plain Euler step.
  const Pose before = est.estimate();
  ASSERT_EQ(est.commitPlan(1, constantPlan(1, u)), PlanStatus::kCommitted);
  EXPECT_DOUBLE_EQ(est.estimate().x, before.x + u.v * o.ekf.ts_s * std::cos(before.theta));
  EXPECT_DOUBLE_EQ(est.estimate().y, before.y + u.v * o.ekf.ts_s * std::sin(before.theta));
  EXPECT_DOUBLE_EQ(est.estimate().theta, before.theta + u.omega * o.ekf.ts_s);
  // A certain lag of 0 is the paper's belief, bit for bit.
  StateEstimatorOptions certain;
  certain.actuation_lag_probabilities = {1.0};
  StateEstimator a(certain), b{StateEstimatorOptions{}};
  for (Slot k = 0; k < 20; ++k) {
    const Input varying{0.05 * static_cast<double>(k), 0.1 - 0.01 * static_cast<double>(k)};
    a.commitPlan(k, constantPlan(k, varying));
    b.commitPlan(k, constantPlan(k, varying));
  }
  EXPECT_EQ(a.estimate().x, b.estimate().x);
  EXPECT_EQ(a.estimate().theta, b.estimate().theta);
  EXPECT_EQ(a.covariance(), b.covariance());
}

struct LotteryRun {
  double squared_error = 0.0;
  double nees = 0.0;
  long scored_slots = 0;
};

// The actuator's lottery simulated: every 10 slots the controller changes its
// mind (a new constant plan, speed and yaw rate redrawn), each slot it
// commits its plan, and the vehicle applies the plan of j slots ago with
// probability w_j (the nominal C->A link) plus the input disturbance. A
// reading on time every slot. Returns the pooled position error and NEES
// (2-D) of the prior for each next slot, after a 100-slot burn-in.
LotteryRun lotteryRun(bool expected_actuation, std::uint64_t seed) {
  const std::vector<double> w = actuationLagProbabilities(0.037, 1, 5);
  StateEstimatorOptions o;
  o.ekf.initial_pose = Pose{3.0, 1.0, 0.4};
  if (expected_actuation) o.actuation_lag_probabilities = w;
  StateEstimator est(o);
  RandomStream plans(seed, "test.plans"), lottery(seed, "test.lottery"), disturbance(seed, "test.disturbance"),
      noise(seed, "test.noise");
  Pose truth = o.ekf.initial_pose;
  std::vector<Input> committed;
  Input current{};
  LotteryRun out;
  for (Slot k = 0; k < 600; ++k) {
    const RangeBearing clean = beaconRangeBearing(truth);
    const RangeBearing z{clean.range + noise.gaussian(o.ekf.range_std),
                         wrapAngle(clean.bearing + noise.gaussian(o.ekf.bearing_std))};
    est.fuseMeasurement(z, k, k);
    if (k % 10 == 0) current = Input{0.5 + plans.gaussian(0.3), plans.gaussian(1.0)};
    committed.push_back(current);
    est.commitPlan(k, constantPlan(k, current));
    double draw = lottery.uniform();
    std::size_t lag = 0;
    while (lag + 1 < w.size() && draw >= w[lag]) draw -= w[lag++];
    const Input applied = lag > static_cast<std::size_t>(k) ? Input{} : committed[k - lag];
    truth = stepUnicycle(truth,
                         Input{applied.v + disturbance.gaussian(o.ekf.process_speed_std),
                               applied.omega + disturbance.gaussian(o.ekf.process_yaw_rate_std)},
                         o.ekf.ts_s);
    truth.theta = wrapAngle(truth.theta);
    if (k < 100) continue;
    const Eigen::Vector2d e(est.estimate().x - truth.x, est.estimate().y - truth.y);
    out.squared_error += e.squaredNorm();
    out.nees += e.dot(est.covariance().topLeftCorner<2, 2>().inverse() * e);
    ++out.scored_slots;
  }
  return out;
}

TEST(StateEstimatorExpectedActuation, StaysConsistentWhereThePapersBeliefIsOverconfident) {
  // Believing U*_k[0] applied, the filter's heading drifts by the plans'
  // disagreement, which its covariance knows nothing of: mean NEES far above
  // its expectation of 2. The expected input keeps it near 2 and the error
  // lower (these 20 seeds: NEES 2.17 against 5.83, RMS error 0.90 times).
  LotteryRun expected, paper;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const LotteryRun e = lotteryRun(true, seed), p = lotteryRun(false, seed);
    for (auto [sum, run] : {std::pair{&expected, &e}, std::pair{&paper, &p}}) {
      sum->squared_error += run->squared_error;
      sum->nees += run->nees;
      sum->scored_slots += run->scored_slots;
    }
  }
  const double nees_expected = expected.nees / expected.scored_slots, nees_paper = paper.nees / paper.scored_slots;
  const double ratio = std::sqrt(expected.squared_error / paper.squared_error);
  std::printf("mean NEES %.2f (paper's belief %.2f), RMS error ratio %.3f\n", nees_expected, nees_paper, ratio);
  EXPECT_GT(nees_expected, 1.0);
  EXPECT_LT(nees_expected, 3.0);
  EXPECT_GT(nees_paper, 2.0 * nees_expected);
  EXPECT_LT(ratio, 1.0);
}

TEST(StateEstimatorExpectedActuation, RejectsProbabilitiesThatAreNotADistribution) {
  for (const std::vector<double>& bad :
       {std::vector<double>{0.5, 0.4}, std::vector<double>{1.2, -0.2}, std::vector<double>(300, 1.0 / 300)}) {
    StateEstimatorOptions o;
    o.actuation_lag_probabilities = bad;
    EXPECT_THROW(StateEstimator{o}, std::invalid_argument);
  }
}

}  // namespace
}  // namespace ugv
