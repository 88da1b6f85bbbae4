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
// A controller joining a run under way (a restart) is built with a
// RejoinHold: until EstimateTrust says its estimate is trustworthy it fuses
// readings but plans nothing and sends stop sequences (status
// kHeldStatusName), believing the vehicle stopped, which it then is. When
// its prior came from its predecessor's last plan (rejoin_prior.hpp), a
// reading the filter's gate rejects before that means the vehicle did not
// go where the plan took it: the filter starts again, at that slot, from
// the hold's uninformative fallback, under the fallback's trust rule.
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

/// How a controller joining a run under way holds the vehicle (above).
struct RejoinHold {
  EstimateTrustOptions trust;
  /// For a prior from the predecessor's plan: the estimator to start again
  /// from (its first_slot is replaced by the slot of the contradiction) and
  /// its trust rule. None for an uninformative prior.
  std::optional<StateEstimatorOptions> fallback;
  EstimateTrustOptions fallback_trust;
};

class MpcController final : public Controller {
 public:
  MpcController(const StateEstimatorOptions& estimator, const MpcOptions& mpc,
                const UncertaintyMarginOptions& uncertainty_margin, const ReferenceTrajectory& reference,
                const std::optional<RejoinHold>& rejoin = std::nullopt);

  ControlDecision step(Slot k, const SensorReading* fresh) override;
  /// Fuses each reading when the estimator fuses older measurements
  /// (StateEstimatorOptions::fuse_older_readings, compensation paper), or
  /// ignores them all.
  void observeOlder(Slot k, const std::vector<SensorReading>& older) override;
  /// The next step's plan ends by `deadline` (MpcPlanner::deadlineWithin).
  void setSlotDeadline(const Deadline& deadline) override { slot_deadline_ = deadline; }

  const StateEstimator& estimator() const { return estimator_; }
  const MpcPlanner& planner() const { return planner_; }
  /// A reading contradicted the prior from the predecessor's plan, which was
  /// discarded for the fallback.
  bool informedPriorDiscarded() const { return prior_discarded_; }

 private:
  /// A stop sequence, committed to the estimator.
  ControlDecision hold(Slot k);

  /// While holding on a prior from the predecessor's plan: starts the
  /// fallback's filter at slot k if the gate rejected a reading since the
  /// last look; true if it did.
  bool discardContradictedPrior(Slot k);

  StateEstimator estimator_;
  MpcPlanner planner_;
  std::optional<EstimateTrust> trust_;
  std::optional<RejoinHold> rejoin_;
  long outliers_seen_ = 0;  ///< the estimator's rejected_outlier count at the last look
  bool prior_discarded_ = false;
  UncertaintyMarginOptions uncertainty_margin_;
  std::vector<Obstacle> observed_obstacles_;
  /// Generation slot of the reading the obstacles came from; none before the first.
  std::optional<Slot> obstacles_observed_at_;
  Deadline slot_deadline_;  ///< none until real time sets one
};

}  // namespace ugv
