// One scenario of deploy/scenarios/ run to its end through the single-process
// loop, for the end-to-end tests of this folder.
#pragma once

#include <string>
#include <vector>

#include "scenario/scenario_config.hpp"
#include "sim/core/metrics.hpp"
#include "sim/core/simulation.hpp"

namespace ugv {

inline RunMetrics runScenario(const std::string& name, std::uint64_t seed, std::vector<std::string> overrides = {}) {
  const ScenarioConfig config =
      loadScenario(std::string(UGV_SOURCE_DIR) + "/deploy/scenarios/" + name + ".yaml", overrides, seed);
  Simulation simulation(config);
  return computeMetrics(runToEnd(simulation), config);
}

}  // namespace ugv
