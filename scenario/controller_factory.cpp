#include "scenario/controller_factory.hpp"

#include "controller/baselines/lqr_controller.hpp"
#include "controller/baselines/mpc_basic_controller.hpp"
#include "controller/mpc/mpc_controller.hpp"
#include "controller/baselines/pid_controller.hpp"

namespace ugv {

std::unique_ptr<Controller> makeController(const ScenarioConfig& config) {
  const ReferenceTrajectory reference(config.reference);
  const ControllerConfig& c = config.controller;
  // Every method starts from the same prior: the scenario's initial pose.
  const Pose& initial = c.estimator.ekf.initial_pose;
  switch (c.algorithm) {
    case ControllerAlgorithm::kMpc:
      return std::make_unique<MpcController>(c.estimator, c.mpc, c.uncertainty_margin, reference);
    case ControllerAlgorithm::kMpcBasic:
      return std::make_unique<MpcBasicController>(initial, c.mpc, reference);
    case ControllerAlgorithm::kPid:
      return std::make_unique<PidController>(c.pid, initial, reference);
    case ControllerAlgorithm::kLqr:
      return std::make_unique<LqrController>(c.lqr, initial, reference);
  }
  return nullptr;
}

}  // namespace ugv
