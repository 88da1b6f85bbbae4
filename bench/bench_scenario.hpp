// The command line both benchmarks take: SCENARIO.yaml [key=value ...].
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "scenario/config_error.hpp"
#include "scenario/scenario_config.hpp"

namespace ugv {

/// The scenario named on the command line with its overrides, or nothing
/// after printing why; `exit_code` is then what main() should return.
inline std::optional<ScenarioConfig> benchScenario(int argc, char** argv, int& exit_code) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENARIO.yaml [key=value ...]\n", argv[0]);
    exit_code = 2;
    return std::nullopt;
  }
  try {
    return loadScenario(argv[1], std::vector<std::string>(argv + 2, argv + argc));
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "config error: %s\n", e.what());
    exit_code = kConfigErrorExitCode;
    return std::nullopt;
  }
}

}  // namespace ugv
