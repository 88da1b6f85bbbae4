// The paper's scheme (Algorithm 1, controller side): compensator + EKF feeding
// the multiple-shooting MPC, which sends its whole optimal sequence.
//
// Obstacles come from the freshest sensor reading; they are extrapolated at
// constant velocity from the slot they were observed in to the current slot,
// and further over the horizon by the planner. Each is inflated by the
// estimate's uncertainty along its direction (uncertainty_margin.hpp) before
// the planner sees it.
//
// Until its first reading it knows nothing of the obstacles, so it plans
// nothing and sends stop sequences (status kHeldStatusName): a plan made
// without them drove the point-stabilisation robot into the obstacle's
// safety disc, which sits 1.7 cm from the start, and the next 0.3 s went on
// backing out of it. The first reading comes within max_delay of the S->C
// link unless it is lost: a few slots.
//
// A controller joining a run under way (a restart) is built with
// `hold_until_trusted`: until EstimateTrust says its estimate is trustworthy
// it fuses readings but plans nothing and sends stop sequences (status
// kHeldStatusName), believing the vehicle stopped, which it then is.
//
// Owns its estimator and planner; not copyable (held by pointer as a Controller).
#pragma once

#include <optional>
#include <vector>

#include "controller/controller.hpp"
#include "controller/mpc/mpc_planner.hpp"
#include "controller/estimation/estimate_trust.hpp"
#include "controller/mpc/uncertainty_margin.hpp"
#include "controller/estimation/state_estimator.hpp"

namespace ugv {

class MpcController final : public Controller {
 public:
  MpcController(const StateEstimatorOptions& estimator, const MpcOptions& mpc,
                const UncertaintyMarginOptions& uncertainty_margin, const ReferenceTrajectory& reference,
                const std::optional<EstimateTrustOptions>& hold_until_trusted = std::nullopt);

  ControlDecision step(Slot k, const SensorReading* fresh) override;
  /// Fuses each reading when the estimator fuses older measurements
  /// (StateEstimatorOptions::fuse_older_readings, compensation paper), or
  /// ignores them all.
  void observeOlder(Slot k, const std::vector<SensorReading>& older) override;

  const StateEstimator& estimator() const { return estimator_; }
  const MpcPlanner& planner() const { return planner_; }

 private:
  /// A stop sequence, committed to the estimator.
  ControlDecision hold(Slot k);

  StateEstimator estimator_;
  MpcPlanner planner_;
  std::optional<EstimateTrust> trust_;
  UncertaintyMarginOptions uncertainty_margin_;
  std::vector<Obstacle> observed_obstacles_;
  /// Generation slot of the reading the obstacles came from; none before the first.
  std::optional<Slot> obstacles_observed_at_;
};

}  // namespace ugv
