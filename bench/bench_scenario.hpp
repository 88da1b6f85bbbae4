// The command line both benchmarks take: SCENARIO.yaml [MORE.yaml ...]
// [key=value ...]; later files override earlier ones key by key (as
// --config A --config B), key=value arguments are --set overrides.
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "scenario/command_line.hpp"
#include "scenario/config_error.hpp"
#include "scenario/scenario_config.hpp"

namespace ugv {

/// The scenario named on the command line with its overrides (`description`
/// heads the --help text), or nothing after printing why (or the usage, for
/// --help); `exit_code` is then what main() should return: 0 after --help,
/// 2 after a bad argument or configuration.
inline std::optional<ScenarioConfig> benchScenario(int argc, char** argv, const std::string& description,
                                                   int& exit_code) {
  CLI::App app{description};
  std::vector<std::string> arguments;
  app.add_option("arguments", arguments,
                 "SCENARIO.yaml [MORE.yaml ...] [key=value ...]: later files override earlier ones key by key, "
                 "key=value arguments are --set overrides")
      ->required();
  if (const std::optional<int> code = parseCommandLine(app, argc, argv)) {
    exit_code = *code;
    return std::nullopt;
  }
  try {
    std::vector<std::string> files, overrides;
    for (const std::string& arg : arguments) (arg.find('=') == std::string::npos ? files : overrides).push_back(arg);
    return loadScenario(files, overrides);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "config error: %s\n", e.what());
    exit_code = kConfigErrorExitCode;
    return std::nullopt;
  }
}

}  // namespace ugv
