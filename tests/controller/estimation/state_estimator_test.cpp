#include "controller/estimation/state_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>
#include <Eigen/LU>

#include "common/angles.hpp"
#include "common/beacon_model.hpp"
#include "estimator_sim.hpp"

namespace ugv {
namespace {

constexpr double kTs = 0.01;
const Pose kTruth0{3.0, 1.0, 0.4};

Input command(Slot t) { return Input{0.5, 0.4 * std::sin(0.05 * static_cast<double>(t))}; }

// The plan "solved" at slot k: exactly the inputs that will be applied.
ControlSequence plan(Slot k, int length = 10) {
  ControlSequence p;
  p.generation_slot = k;
  for (int i = 0; i < length; ++i) p.inputs.push_back(command(k + i));
  return p;
}

testing::TruthRun noiselessTruth(int slots) {
  return testing::simulateTruth(kTruth0, command, slots, kTs, testing::TruthNoise{}, 1);
}

testing::TruthRun noisyTruth(int slots, std::uint64_t seed) {
  const EkfOptions d;
  return testing::simulateTruth(
      kTruth0, command, slots, kTs,
      testing::TruthNoise{d.process_speed_std, d.process_yaw_rate_std, d.range_std, d.bearing_std},
      seed);
}

StateEstimatorOptions options(CompensationMode mode) {
  StateEstimatorOptions o;
  o.compensation = mode;
  o.ekf.ts_s = kTs;
  o.ekf.initial_pose = Pose{kTruth0.x + 0.2, kTruth0.y - 0.1, kTruth0.theta + 0.05};
  o.ekf.initial_std = {0.3, 0.3, 0.1};
  return o;
}

// Runs slots [0, until) of the loop of the file comment in state_estimator.hpp:
// at slot k, fuse z_j for every (j, k) in `deliveries`, then commit plan(k).
// Leaves the estimator at slot `until` without fusing there.
void runLoop(StateEstimator* est, const testing::TruthRun& run,
             const std::multimap<Slot, Slot>& deliveries, Slot until, int plan_length = 10) {
  for (Slot k = est->slot(); k < until; ++k) {
    const auto [first, last] = deliveries.equal_range(k);
    for (auto it = first; it != last; ++it) {
      const FuseResult r = est->fuseMeasurement(run.measurements[it->second], it->second, k);
      ASSERT_EQ(r.status, FuseStatus::kApplied) << "z_" << it->second << " at " << k;
    }
    ASSERT_EQ(est->commitPlan(k, plan(k, plan_length)), PlanStatus::kCommitted);
  }
}

// The reference: a plain EKF that receives each z_j at slot j, with the same
// believed inputs.
Ekf onTimeFilter(const EkfOptions& o, const testing::TruthRun& run, const std::vector<Slot>& fused,
                 Slot until) {
  Ekf ekf(o);
  for (Slot t = 0; t < until; ++t) {
    for (Slot j : fused) {
      if (j == t) ekf.update(run.measurements[j]);
    }
    ekf.predict(command(t));
  }
  return ekf;
}

void expectSameFilter(const StateEstimator& est, const Ekf& ref) {
  EXPECT_NEAR(est.estimate().x, ref.estimate().x, 1e-12);
  EXPECT_NEAR(est.estimate().y, ref.estimate().y, 1e-12);
  EXPECT_NEAR(wrapAngle(est.estimate().theta - ref.estimate().theta), 0.0, 1e-12);
  EXPECT_TRUE(est.covariance().isApprox(ref.covariance(), 1e-12));
}

TEST(StateEstimator, PaperCompensationReproducesTrueCurrentPosition) {
  const testing::TruthRun run = noiselessTruth(60);
  for (int plan_length : {10, 3}) {  // 3 < delay: the tail uses believed inputs
    StateEstimatorOptions o = options(CompensationMode::kPaper);
    o.ekf.initial_pose = Pose{kTruth0.x + 0.01, kTruth0.y - 0.01, kTruth0.theta};
    o.ekf.initial_std = {1.0, 1.0, 1e-9};  // heading known, as the compensator assumes
    o.ekf.process_speed_std = o.ekf.process_yaw_rate_std = 0.0;
    o.ekf.range_std = o.ekf.bearing_std = 1e-6;
    StateEstimator est(o);
    runLoop(&est, run, {}, 50, plan_length);

    const FuseResult r = est.fuseMeasurement(run.measurements[40], 40, 50);
    ASSERT_EQ(r.status, FuseStatus::kApplied);
    EXPECT_EQ(r.update, UpdateStatus::kFused);
    const RangeBearing truth_now = beaconRangeBearing(run.poses[50]);
    EXPECT_NEAR(r.fused_measurement.range, truth_now.range, 1e-12);
    EXPECT_NEAR(r.fused_measurement.bearing, truth_now.bearing, 1e-12);
    EXPECT_NEAR(est.estimate().x, run.poses[50].x, 1e-4);
    EXPECT_NEAR(est.estimate().y, run.poses[50].y, 1e-4);
  }
}

// Near the beacon a noisy range can be negative. z_40 below reads -0.1 m on
// the true bearing 0 (the robot is at (0.25, 0), so the range noise is -0.35 m).
// Inverted literally it is (-0.1, 0); rolled 5 slots at 0.5 m/s along
// heading 0 it is (-0.075, 0). Written as (0.075, pi) its bearing would be pi
// off the measured ray; the compensator writes it as (-0.075, 0).
TEST(StateEstimator, PaperCompensationKeepsTheBearingOfANegativeRange) {
  const auto straight = [](Slot) { return Input{0.5, 0.0}; };
  const testing::TruthRun run =
      testing::simulateTruth(Pose{0.05, 0.0, 0.0}, straight, 60, kTs, testing::TruthNoise{}, 1);
  StateEstimatorOptions o = options(CompensationMode::kPaper);
  o.ekf.initial_pose = run.poses[0];
  StateEstimator est(o);
  for (Slot k = 0; k < 45; ++k) {
    ControlSequence p;
    p.generation_slot = k;
    p.inputs.assign(10, straight(k));
    ASSERT_EQ(est.commitPlan(k, p), PlanStatus::kCommitted);
  }
  ASSERT_NEAR(run.poses[40].x, 0.25, 1e-12);
  const RangeBearing negative_range{-0.1, 0.0};
  const FuseResult r = est.fuseMeasurement(negative_range, 40, 45);
  ASSERT_EQ(r.status, FuseStatus::kApplied);
  EXPECT_NEAR(r.fused_measurement.range, -0.075, 1e-12);
  EXPECT_NEAR(r.fused_measurement.bearing, 0.0, 1e-12);
  // The bearing agrees with the estimate, so only the range pulls it, along
  // the ray: y stays 0.
  EXPECT_NEAR(est.estimate().y, 0.0, 1e-12);
  EXPECT_LT(est.estimate().x, run.poses[45].x);
}

TEST(StateEstimator, NoneFusesDelayedMeasurementAsIs) {
  const testing::TruthRun run = noiselessTruth(60);
  StateEstimatorOptions o = options(CompensationMode::kNone);
  StateEstimator est(o);
  runLoop(&est, run, {}, 50);
  const FuseResult r = est.fuseMeasurement(run.measurements[40], 40, 50);
  EXPECT_EQ(r.fused_measurement.range, run.measurements[40].range);
  EXPECT_EQ(r.fused_measurement.bearing, run.measurements[40].bearing);

  Ekf ref = onTimeFilter(o.ekf, run, {}, 50);  // predicted to 50, then z_40 as if z_50
  ref.update(run.measurements[40]);
  expectSameFilter(est, ref);
}

TEST(StateEstimator, NonePullsTowardStalePositionPaperDoesNot) {
  const testing::TruthRun run = noiselessTruth(60);
  StateEstimatorOptions o = options(CompensationMode::kNone);
  o.ekf.initial_pose = Pose{kTruth0.x + 0.01, kTruth0.y - 0.01, kTruth0.theta};
  o.ekf.initial_std = {1.0, 1.0, 1e-9};
  o.ekf.range_std = o.ekf.bearing_std = 1e-6;
  StateEstimator none(o);
  runLoop(&none, run, {}, 50);
  none.fuseMeasurement(run.measurements[40], 40, 50);
  // 10 slots at 0.5 m/s: the stale fix is 5 cm behind.
  EXPECT_NEAR(std::hypot(none.estimate().x - run.poses[40].x, none.estimate().y - run.poses[40].y),
              0.0, 1e-4);
  EXPECT_GT(std::hypot(none.estimate().x - run.poses[50].x, none.estimate().y - run.poses[50].y),
            0.045);
}

TEST(StateEstimator, ReplayEqualsOnTimeFilterWithKnownInputs) {
  const testing::TruthRun run = noisyTruth(50, 3);
  StateEstimator est(options(CompensationMode::kReplay));
  // (delivered at, generated at): delays 4, 0, 6, 7.
  runLoop(&est, run, {{9, 5}, {12, 12}, {26, 20}, {40, 33}}, 45);
  expectSameFilter(est,
                   onTimeFilter(options(CompensationMode::kReplay).ekf, run, {5, 12, 20, 33}, 45));
  EXPECT_EQ(est.counters().fused, 4);
}

TEST(StateEstimator, ReplayAdvancesAnchorOutOfShortHistory) {
  const testing::TruthRun run = noisyTruth(50, 4);
  StateEstimatorOptions o = options(CompensationMode::kReplay);
  o.history_slots = 8;
  StateEstimator est(o);
  // z_25 at 30: the anchor (slot 0) has left the history and was advanced.
  // z_29 at 35: history covers 27..34; the anchor at 25 was advanced again.
  runLoop(&est, run, {{30, 25}, {35, 29}}, 40);
  expectSameFilter(est, onTimeFilter(o.ekf, run, {25, 29}, 40));
}

TEST(StateEstimator, EachMeasurementFusedOnce) {
  // The paper's rule: only a measurement fresher than the last fused.
  const testing::TruthRun run = noisyTruth(20, 5);
  for (CompensationMode mode :
       {CompensationMode::kPaper, CompensationMode::kNone, CompensationMode::kReplay}) {
    StateEstimatorOptions o = options(mode);
    o.fuse_older_readings = false;
    StateEstimator est(o);
    runLoop(&est, run, {}, 9);
    EXPECT_EQ(est.fuseMeasurement(run.measurements[5], 5, 9).status, FuseStatus::kApplied);
    const Pose after = est.estimate();
    EXPECT_EQ(est.fuseMeasurement(run.measurements[5], 5, 9).status, FuseStatus::kNotFresher);
    EXPECT_EQ(est.fuseMeasurement(run.measurements[4], 4, 9).status, FuseStatus::kNotFresher);
    EXPECT_EQ(est.estimate().x, after.x);
    EXPECT_EQ(est.counters().not_fresher, 2);
    EXPECT_EQ(est.counters().fused, 1);
  }
}

TEST(StateEstimator, FusesAnOlderMeasurementOnceAtItsOwnSlot) {
  const testing::TruthRun run = noisyTruth(20, 5);
  const StateEstimatorOptions o = options(CompensationMode::kPaper);  // fuse_older_readings by default
  StateEstimator paper(o);
  runLoop(&paper, run, {}, 9);
  const FuseResult fresh = paper.fuseMeasurement(run.measurements[7], 7, 9);
  EXPECT_EQ(fresh.status, FuseStatus::kApplied);
  EXPECT_EQ(paper.fuseMeasurement(run.measurements[5], 5, 9).status, FuseStatus::kApplied);
  // z_5 goes in at slot 5, from the filter as it was there, and the slots
  // since are re-run with their believed inputs and their fusions (z_7,
  // compensated to slot 9 when it came): the filter that had z_5 on time.
  Ekf reference(o.ekf);
  for (Slot t = 0; t < 5; ++t) reference.predict(command(t));
  reference.update(run.measurements[5]);
  for (Slot t = 5; t < 9; ++t) reference.predict(command(t));
  reference.update(fresh.fused_measurement);
  expectSameFilter(paper, reference);
  const Pose after_both = paper.estimate();
  EXPECT_EQ(paper.fuseMeasurement(run.measurements[5], 5, 9).status, FuseStatus::kAlreadyFused);
  EXPECT_EQ(paper.fuseMeasurement(run.measurements[7], 7, 9).status, FuseStatus::kAlreadyFused);
  EXPECT_EQ(paper.estimate().x, after_both.x);
  EXPECT_EQ(paper.counters().fused, 2);
  EXPECT_EQ(paper.counters().already_fused, 2);
  // kNone and kReplay keep the freshest-only rule whatever the option says.
  for (CompensationMode mode : {CompensationMode::kNone, CompensationMode::kReplay}) {
    StateEstimator est(options(mode));
    runLoop(&est, run, {}, 9);
    EXPECT_EQ(est.fuseMeasurement(run.measurements[7], 7, 9).status, FuseStatus::kApplied);
    EXPECT_EQ(est.fuseMeasurement(run.measurements[5], 5, 9).status, FuseStatus::kNotFresher);
  }
}

// Uniform 0..5-slot delays, as on the paper's S->C link, so packets overtake
// one another. Each slot the freshest arrival is offered (refused unless it
// is fresher than the last fused, under the paper's rule) and, first, the
// others, as ControllerStation passes them over.
struct OvertakingRun {
  long fused = 0;             ///< measurements the filter took (fused or gated)
  double squared_error = 0;   ///< sum over the second half of |p_hat - p|^2
  double nees = 0;            ///< sum over the second half of e^T P^-1 e (position)
  int scored_slots = 0;
};

OvertakingRun overtakingRun(bool fuse_older, std::uint64_t seed) {
  const int slots = 600, max_delay = 5;
  const testing::TruthRun run = noisyTruth(slots, seed);
  StateEstimatorOptions o = options(CompensationMode::kPaper);
  o.fuse_older_readings = fuse_older;
  StateEstimator est(o);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> delay(0, max_delay);
  std::multimap<Slot, Slot> arrivals;  // arrival slot -> measurement slot
  for (Slot j = 0; j < slots; ++j) arrivals.emplace(j + delay(rng), j);
  OvertakingRun out;
  for (Slot k = 0; k < slots; ++k) {
    std::vector<Slot> arrived;
    const auto [first, last] = arrivals.equal_range(k);
    for (auto it = first; it != last; ++it) arrived.push_back(it->second);
    std::sort(arrived.begin(), arrived.end());
    for (std::size_t i = 0; i + 1 < arrived.size() && fuse_older; ++i) {
      EXPECT_EQ(est.fuseMeasurement(run.measurements[arrived[i]], arrived[i], k).status, FuseStatus::kApplied);
    }
    if (!arrived.empty()) est.fuseMeasurement(run.measurements[arrived.back()], arrived.back(), k);
    if (k >= slots / 2) {
      const Eigen::Vector2d e(est.estimate().x - run.poses[k].x, est.estimate().y - run.poses[k].y);
      out.squared_error += e.squaredNorm();
      out.nees += e.dot(est.covariance().topLeftCorner<2, 2>().inverse() * e);
      ++out.scored_slots;
    }
    est.commitPlan(k, plan(k));
  }
  const StateEstimatorCounters& c = est.counters();
  out.fused = c.fused + c.range_only + c.position_fix + c.rejected_outlier + c.rejected_non_finite;
  return out;
}

TEST(StateEstimator, FusingOlderMeasurementsAtTheirSlotUsesEveryOneAndStaysConsistent) {
  // With the option every measurement that arrived is fused once (those of
  // the last max_delay slots may still be in flight); without it a large
  // share is dropped. Over 30 seeds the pooled position error is lower with
  // them all (0.67 of the freshest-only one over 199 seeds; single runs
  // vary, 37 of 199 were worse), and the filter stays consistent: the mean
  // NEES of the 2-D position is near its expectation, 2, in both (1.77 and
  // 1.84 over 39 seeds), not above it as an overconfident filter's would be.
  OvertakingRun all, freshest;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const OvertakingRun a = overtakingRun(true, seed), f = overtakingRun(false, seed);
    EXPECT_GE(a.fused, 600 - 5) << "seed " << seed;
    EXPECT_LE(a.fused, 600) << "seed " << seed;
    EXPECT_LT(f.fused, 0.8 * a.fused) << "seed " << seed;
    all.squared_error += a.squared_error;
    all.nees += a.nees;
    all.scored_slots += a.scored_slots;
    freshest.squared_error += f.squared_error;
    freshest.nees += f.nees;
    freshest.scored_slots += f.scored_slots;
  }
  const double ratio = std::sqrt(all.squared_error / freshest.squared_error);
  EXPECT_LT(ratio, 0.85);
  const double nees_all = all.nees / all.scored_slots, nees_freshest = freshest.nees / freshest.scored_slots;
  EXPECT_GT(nees_all, 1.0);
  EXPECT_LT(nees_all, 3.0);
  EXPECT_LT(nees_all, 1.3 * nees_freshest);
  std::printf("RMS ratio %.3f, mean NEES %.2f (freshest only %.2f)\n", ratio, nees_all, nees_freshest);
}

TEST(StateEstimator, RefusesMeasurementOlderThanHistory) {
  const testing::TruthRun run = noisyTruth(30, 6);
  for (CompensationMode mode :
       {CompensationMode::kPaper, CompensationMode::kNone, CompensationMode::kReplay}) {
    StateEstimatorOptions o = options(mode);
    o.history_slots = 8;
    StateEstimator est(o);
    runLoop(&est, run, {}, 20);  // history covers slots 12..19
    const Pose before = est.estimate();
    EXPECT_EQ(est.fuseMeasurement(run.measurements[11], 11, 20).status, FuseStatus::kTooOld);
    EXPECT_EQ(est.estimate().x, before.x);
    EXPECT_EQ(est.counters().too_old, 1);
    EXPECT_EQ(est.fuseMeasurement(run.measurements[12], 12, 20).status, FuseStatus::kApplied);
  }
}

TEST(StateEstimator, RefusesFutureAndWrongSlot) {
  StateEstimator est(options(CompensationMode::kPaper));
  EXPECT_EQ(est.fuseMeasurement(RangeBearing{1.0, 0.0}, 1, 0).status, FuseStatus::kFromFuture);
  EXPECT_EQ(est.fuseMeasurement(RangeBearing{1.0, 0.0}, 0, 1).status, FuseStatus::kWrongSlot);
  EXPECT_EQ(est.commitPlan(1, plan(1)), PlanStatus::kWrongSlot);
  EXPECT_EQ(est.commitPlan(0, plan(1)), PlanStatus::kWrongSlot);  // generation_slot != k
  EXPECT_EQ(est.slot(), 0);
  EXPECT_EQ(est.counters().from_future, 1);
  EXPECT_EQ(est.counters().wrong_slot, 3);
}

TEST(StateEstimator, InvalidPlanContinuesLastCommittedPlanThenStops) {
  StateEstimatorOptions o;
  o.ekf.ts_s = kTs;
  StateEstimator est(o);  // starts at the origin, heading 0
  ControlSequence p{0, {Input{1.0, 0.0}, Input{2.0, 0.0}, Input{3.0, 0.0}}};
  EXPECT_EQ(est.commitPlan(0, p), PlanStatus::kCommitted);
  EXPECT_NEAR(est.estimate().x, 0.01, 1e-15);
  EXPECT_EQ(est.commitPlan(1, ControlSequence{1, {}}), PlanStatus::kRejectedInvalid);
  EXPECT_NEAR(est.estimate().x, 0.03, 1e-15);  // believed U*_0[1]
  ControlSequence nan_plan{2, {Input{std::numeric_limits<double>::quiet_NaN(), 0.0}}};
  EXPECT_EQ(est.commitPlan(2, nan_plan), PlanStatus::kRejectedInvalid);
  EXPECT_NEAR(est.estimate().x, 0.06, 1e-15);  // believed U*_0[2]
  EXPECT_EQ(est.commitPlan(3, ControlSequence{3, {}}), PlanStatus::kRejectedInvalid);
  EXPECT_NEAR(est.estimate().x, 0.06, 1e-15);  // U*_0 exhausted: believed stop
  EXPECT_EQ(est.slot(), 4);
  EXPECT_EQ(est.counters().plans_committed, 1);
  EXPECT_EQ(est.counters().plans_rejected, 3);
}

TEST(StateEstimator, CompensationModeNames) {
  for (CompensationMode mode :
       {CompensationMode::kPaper, CompensationMode::kNone, CompensationMode::kReplay}) {
    EXPECT_EQ(parseCompensationMode(toString(mode)), mode);
  }
  EXPECT_EQ(toString(CompensationMode::kReplay), "replay");
  EXPECT_FALSE(parseCompensationMode("Paper").has_value());
  EXPECT_THROW(StateEstimator([] {
                 StateEstimatorOptions o;
                 o.history_slots = 0;
                 return o;
               }()),
               std::invalid_argument);
}

// A fixed 20-slot sensor delay on a noisy run; returns the position RMS error.
double delayedRunRms(CompensationMode mode, std::uint64_t seed, std::vector<Pose>* estimates) {
  const int slots = 600, delay = 20;
  const testing::TruthRun run = noisyTruth(slots, seed);
  StateEstimator est(options(mode));
  double sq = 0.0;
  for (Slot k = 0; k < slots; ++k) {
    if (k >= delay) est.fuseMeasurement(run.measurements[k - delay], k - delay, k);
    estimates->push_back(est.estimate());
    if (k >= slots / 2) {
      sq += std::pow(est.estimate().x - run.poses[k].x, 2) +
            std::pow(est.estimate().y - run.poses[k].y, 2);
    }
    est.commitPlan(k, plan(k));
  }
  return std::sqrt(sq / (slots / 2));
}

TEST(StateEstimator, SeededDeterminism) {
  for (CompensationMode mode :
       {CompensationMode::kPaper, CompensationMode::kNone, CompensationMode::kReplay}) {
    std::vector<Pose> a, b, c;
    delayedRunRms(mode, 7, &a);
    delayedRunRms(mode, 7, &b);
    delayedRunRms(mode, 8, &c);
    ASSERT_EQ(a.size(), b.size());
    bool differs = false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].x, b[i].x);
      EXPECT_EQ(a[i].theta, b[i].theta);
      differs = differs || a[i].x != c[i].x;
    }
    EXPECT_TRUE(differs);
  }
}

TEST(StateEstimator, CompensationBeatsStaleFusionUnderDelay) {
  std::vector<Pose> ignored;
  const double none = delayedRunRms(CompensationMode::kNone, 11, &ignored);
  const double paper = delayedRunRms(CompensationMode::kPaper, 11, &ignored);
  const double replay = delayedRunRms(CompensationMode::kReplay, 11, &ignored);
  EXPECT_LT(paper, 0.7 * none) << "paper " << paper << " none " << none;
  EXPECT_LT(replay, 0.7 * none) << "replay " << replay << " none " << none;
}

}  // namespace
}  // namespace ugv
