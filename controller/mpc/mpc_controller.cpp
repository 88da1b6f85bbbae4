#include "controller/mpc/mpc_controller.hpp"

#include "common/obstacle_motion.hpp"
#include "controller/mpc/mpc_decision.hpp"

namespace ugv {

MpcController::MpcController(const StateEstimatorOptions& estimator, const MpcOptions& mpc,
                             const UncertaintyMarginOptions& uncertainty_margin,
                             const ReferenceTrajectory& reference)
    : estimator_(estimator), planner_(mpc, reference), uncertainty_margin_(uncertainty_margin) {}

ControlDecision MpcController::step(Slot k, const SensorReading* fresh) {
  if (fresh) {
    estimator_.fuseMeasurement(fresh->measurement, fresh->generation_slot, k);
    observed_obstacles_ = fresh->obstacles;
    obstacles_observed_at_ = fresh->generation_slot;
  }
  const double age_s = static_cast<double>(k - obstacles_observed_at_) * planner_.options().problem.ts_s;
  std::vector<Obstacle> obstacles_now;
  obstacles_now.reserve(observed_obstacles_.size());
  for (const Obstacle& o : observed_obstacles_) obstacles_now.push_back(predictObstacle(o, age_s));

  const Pose estimate = estimator_.estimate();
  const std::vector<Obstacle> kept_clear = inflateByUncertainty(
      obstacles_now, estimate, estimator_.covariance().topLeftCorner<2, 2>(), planner_.options().problem.safety_radius,
      uncertainty_margin_);
  ControlDecision decision = decisionFromPlan(k, estimate, planner_.plan(k, estimate, kept_clear));
  estimator_.commitPlan(k, decision.sequence);
  return decision;
}

}  // namespace ugv
