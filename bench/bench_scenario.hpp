// The command line both benchmarks take: SCENARIO.yaml [MORE.yaml ...]
// [key=value ...]; later files override earlier ones key by key (as
// --config A --config B), key=value arguments are --set overrides.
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
    std::fprintf(stderr, "usage: %s SCENARIO.yaml [MORE.yaml ...] [key=value ...]\n", argv[0]);
    exit_code = 2;
    return std::nullopt;
  }
  try {
    std::vector<std::string> files, overrides;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      (arg.find('=') == std::string::npos ? files : overrides).push_back(arg);
    }
    return loadScenario(files, overrides);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "config error: %s\n", e.what());
    exit_code = kConfigErrorExitCode;
    return std::nullopt;
  }
}

}  // namespace ugv
