// Builds the controller a scenario asks for (controller.algorithm), so that
// ugv_sim and the ugv_controller process construct exactly the same one.
#pragma once

#include <memory>

#include "scenario/scenario_config.hpp"
#include "controller/controller.hpp"

namespace ugv {

std::unique_ptr<Controller> makeController(const ScenarioConfig& config);

}  // namespace ugv
