#include "controller/mpc/mpc_controller.hpp"

#include <utility>

#include "common/obstacle_motion.hpp"
#include "controller/mpc/mpc_decision.hpp"

namespace ugv {
namespace {

std::array<double, 9> covarianceOf(const Eigen::Matrix3d& p) {
  std::array<double, 9> out{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[static_cast<std::size_t>(3 * i + j)] = p(i, j);
  }
  return out;
}

}  // namespace

MpcController::MpcController(const StateEstimatorOptions& estimator, const MpcOptions& mpc,
                             const UncertaintyMarginOptions& uncertainty_margin,
                             const ReferenceTrajectory& reference,
                             const std::optional<RejoinHold>& rejoin)
    : estimator_(estimator), planner_(mpc, reference), rejoin_(rejoin), uncertainty_margin_(uncertainty_margin) {
  if (rejoin_) trust_.emplace(rejoin_->trust);
}

bool MpcController::discardContradictedPrior(Slot k) {
  if (!rejoin_ || !rejoin_->fallback || trust_->trusted()) return false;
  if (estimator_.counters().rejected_outlier == outliers_seen_) return false;
  StateEstimatorOptions fallback = *rejoin_->fallback;
  fallback.first_slot = k;
  estimator_ = StateEstimator(fallback);
  trust_.emplace(rejoin_->fallback_trust);
  rejoin_->fallback.reset();
  outliers_seen_ = 0;
  prior_discarded_ = true;
  return true;
}

ControlDecision MpcController::step(Slot k, const SensorReading* fresh) {
  discardContradictedPrior(k);  // by a reading observeOlder fused
  bool fused = false;
  if (fresh) {
    FuseResult result = estimator_.fuseMeasurement(fresh->measurement, fresh->generation_slot, k);
    if (discardContradictedPrior(k)) result = estimator_.fuseMeasurement(fresh->measurement, fresh->generation_slot, k);
    fused = result.update.has_value() && *result.update != UpdateStatus::kRejectedNonFinite;
    observed_obstacles_ = fresh->obstacles;
    obstacles_observed_at_ = fresh->generation_slot;
  }
  outliers_seen_ = estimator_.counters().rejected_outlier;
  if (trust_ && !trust_->observe(fused, estimator_.covariance())) return hold(k);
  if (!obstacles_observed_at_) return hold(k);
  const double age_s = static_cast<double>(k - *obstacles_observed_at_) * planner_.options().problem.ts_s;
  std::vector<Obstacle> obstacles_now;
  obstacles_now.reserve(observed_obstacles_.size());
  for (const Obstacle& o : observed_obstacles_) obstacles_now.push_back(predictObstacle(o, age_s));

  const Pose estimate = estimator_.estimate();
  const std::vector<Obstacle> kept_clear = inflateByUncertainty(
      obstacles_now, estimate, estimator_.covariance().topLeftCorner<2, 2>(), planner_.options().problem.safety_radius,
      uncertainty_margin_);
  MpcPlan plan = planner_.plan(k, estimate, kept_clear, planner_.deadlineWithin(slot_deadline_));
  ControlDecision decision = decisionFromPlan(k, estimate, std::move(plan));
  decision.covariance = covarianceOf(estimator_.covariance());
  decision.kept_clear = kept_clear;
  estimator_.commitPlan(k, decision.sequence);
  return decision;
}

void MpcController::observeOlder(Slot k, const std::vector<SensorReading>& older) {
  if (!estimator_.fusesOlderMeasurements()) return;
  for (const SensorReading& reading : older) estimator_.fuseMeasurement(reading.measurement, reading.generation_slot, k);
}

ControlDecision MpcController::hold(Slot k) {
  ControlDecision decision;
  decision.estimate = estimator_.estimate();
  decision.covariance = covarianceOf(estimator_.covariance());
  decision.sequence = ControlSequence{k, std::vector<Input>(static_cast<std::size_t>(planner_.options().problem.horizon_slots))};
  decision.status_code = kHeldStatusCode;
  decision.status = kHeldStatusName;
  estimator_.commitPlan(k, decision.sequence);
  return decision;
}

}  // namespace ugv
