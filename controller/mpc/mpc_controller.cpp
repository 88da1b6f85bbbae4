#include "controller/mpc/mpc_controller.hpp"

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
                             const std::optional<EstimateTrustOptions>& hold_until_trusted)
    : estimator_(estimator), planner_(mpc, reference), uncertainty_margin_(uncertainty_margin) {
  if (hold_until_trusted) trust_.emplace(*hold_until_trusted);
}

ControlDecision MpcController::step(Slot k, const SensorReading* fresh) {
  bool fused = false;
  if (fresh) {
    const FuseResult result = estimator_.fuseMeasurement(fresh->measurement, fresh->generation_slot, k);
    fused = result.update.has_value() && *result.update != UpdateStatus::kRejectedNonFinite;
    observed_obstacles_ = fresh->obstacles;
    obstacles_observed_at_ = fresh->generation_slot;
  }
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
  ControlDecision decision = decisionFromPlan(k, estimate, planner_.plan(k, estimate, kept_clear));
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
