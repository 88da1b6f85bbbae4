// The scenario part of every executable's command line: --config (repeat to
// layer files), --set, --seed.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scenario/scenario_config.hpp"

namespace ugv {

/// The scenario a run was started with: every process gets the same.
struct ScenarioArgs {
  std::vector<std::string> config_files;  ///< --config, in order: later files override earlier ones
  std::vector<std::string> overrides;     ///< --set key=value, in order
  std::optional<std::uint64_t> seed;
};

/// Adds --config (repeatable; returned, so that the caller can make it
/// required), --set and --seed to `app`.
inline CLI::Option* addScenarioOptions(CLI::App& app, ScenarioArgs& args) {
  CLI::Option* config = app.add_option(
      "--config", args.config_files,
      "Scenario YAML; repeat to layer files (later ones override earlier ones key by key)");
  config->expected(1)->take_all();
  app.add_option("--set", args.overrides, "Override a key: --set key.path=value (repeatable)");
  app.add_option("--seed", args.seed, "Replace the scenario's seed");
  return config;
}

/// loadScenario() of `args`; throws ConfigError.
inline ScenarioConfig loadScenario(const ScenarioArgs& args) {
  return loadScenario(args.config_files, args.overrides, args.seed);
}

}  // namespace ugv
