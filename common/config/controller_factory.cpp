#include "common/config/controller_factory.hpp"

#include "controller/mpc_controller.hpp"

namespace ugv {

std::unique_ptr<Controller> makeController(const ScenarioConfig& config) {
  const ReferenceTrajectory reference(config.reference);
  switch (config.controller.algorithm) {
    case ControllerAlgorithm::kMpc:
      return std::make_unique<MpcController>(config.controller.estimator, config.controller.mpc,
                                             reference);
  }
  return nullptr;
}

}  // namespace ugv
