#include "scenario/controller_factory.hpp"

#include <optional>

#include "controller/baselines/lqr_controller.hpp"
#include "controller/baselines/mpc_basic_controller.hpp"
#include "common/angles.hpp"
#include "controller/mpc/mpc_controller.hpp"
#include "controller/baselines/pid_controller.hpp"

namespace ugv {
namespace {

// The cited baseline plans with the MPC alone: no route, no detour
// waypoints, no path guide, no motion primitives among its warm starts or fallbacks, and
// the usual one-slot shift as its warm start.
MpcOptions withoutGuidance(MpcOptions mpc) {
  mpc.guidance.route.enabled = false;
  mpc.guidance.detour.enabled = false;
  mpc.guidance.path.enabled = false;
  mpc.warm_start.motion_primitives = false;
  mpc.warm_start.advanced_plan = false;
  mpc.fallback.motion_primitives = false;
  return mpc;
}

// The guided variant keeps the route planner, the detour guide and the
// primitives, but not the path guide: it plans from raw readings (17 cm
// across at 5 m), which stray past the path's replan_deviation_m almost
// every slot, and every replan is a rollout of tenths of a second.
MpcOptions withoutPathGuide(MpcOptions mpc) {
  mpc.guidance.path.enabled = false;
  return mpc;
}

}  // namespace

namespace {

/// The MPC of a controller joining a run under way, held until the estimate
/// is trusted (estimate_trust.hpp): from its predecessor's filter carried
/// forward when that is known (rejoin_prior.hpp), with the uninformative
/// prior at the beacon (the first reading is fused as a position fix) as
/// the fallback, or from that prior alone.
std::unique_ptr<Controller> rejoiningMpc(const ControllerConfig& c, const ReferenceTrajectory& reference) {
  StateEstimatorOptions uninformed = c.estimator;
  uninformed.ekf.initial_pose = Pose{0.0, 0.0, c.rejoin.last_heading_rad.value_or(c.estimator.ekf.initial_pose.theta)};
  uninformed.ekf.initial_std = {c.rejoin.position_std_m, c.rejoin.position_std_m,
                                c.rejoin.last_heading_rad ? c.rejoin.heading_std_rad : kPi};
  if (!c.rejoin.informed_prior) {
    return std::make_unique<MpcController>(uninformed, c.mpc, c.uncertainty_margin, reference,
                                           RejoinHold{c.rejoin.trust, std::nullopt, {}});
  }
  StateEstimatorOptions informed = c.estimator;
  informed.ekf.initial_pose = c.rejoin.informed_prior->pose;
  informed.ekf.initial_std = c.rejoin.informed_prior->std;
  const EstimateTrustOptions informed_trust{c.rejoin.informed_min_fused_readings, c.rejoin.trust.max_position_std_m};
  return std::make_unique<MpcController>(informed, c.mpc, c.uncertainty_margin, reference,
                                         RejoinHold{informed_trust, uninformed, c.rejoin.trust});
}

}  // namespace

std::unique_ptr<Controller> makeController(const ScenarioConfig& config) {
  const ReferenceTrajectory reference(config.reference);
  const ControllerConfig& c = config.controller;
  // Every method starts from the same prior: the scenario's initial pose.
  const Pose& initial = c.estimator.ekf.initial_pose;
  const std::optional<StateEstimatorOptions> baseline_ekf =
      c.baseline_estimator == BaselineEstimator::kEkf ? std::optional(c.estimator) : std::nullopt;
  switch (c.algorithm) {
    case ControllerAlgorithm::kMpc:
      if (c.estimator.first_slot > 0) return rejoiningMpc(c, reference);
      return std::make_unique<MpcController>(c.estimator, c.mpc, c.uncertainty_margin, reference);
    case ControllerAlgorithm::kMpcBasic:
      return std::make_unique<MpcBasicController>(initial, withoutGuidance(c.mpc), reference);
    case ControllerAlgorithm::kMpcBasicGuided:
      return std::make_unique<MpcBasicController>(initial, withoutPathGuide(c.mpc), reference);
    case ControllerAlgorithm::kPid:
      return std::make_unique<PidController>(c.pid, initial, reference, baseline_ekf);
    case ControllerAlgorithm::kLqr:
      return std::make_unique<LqrController>(c.lqr, initial, reference, baseline_ekf);
  }
  return nullptr;
}

}  // namespace ugv
