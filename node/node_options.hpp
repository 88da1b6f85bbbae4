// The command line every distributed process shares (and ugv_merge's
// scenario part of it), the scenario's run id, and where the DDS profile is.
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
  std::string config_file;
  std::vector<std::string> overrides;  ///< --set key=value, in order
  std::optional<std::uint64_t> seed;
};

struct NodeOptions {
  ScenarioArgs scenario;
  int domain = 0;
  std::string profile = "deploy/profiles/loopback.xml";
  std::string profile_name;  ///< empty: the file's first participant profile
  std::string out_dir;
  std::string log_level = "info";
  /// --secure: a deploy/security/make_pki.sh folder; empty: no DDS-Security.
  std::string secure_dir;
};

/// Adds --config, --set, --seed to `app`.
void addScenarioOptions(CLI::App& app, ScenarioArgs& args);
/// Adds the scenario options and --domain, --profile, --profile-name, --out,
/// --log-level, --secure.
void addNodeOptions(CLI::App& app, NodeOptions& options);

/// loadScenario() of `args`; throws ConfigError.
ScenarioConfig loadScenario(const ScenarioArgs& args);

/// The run id of a scenario: runId() of the file's text plus every override,
/// with the effective seed. Processes started with different files,
/// overrides or seeds never accept each other's packets. Throws ConfigError
/// if the file cannot be read.
std::uint64_t scenarioRunId(const ScenarioArgs& args, std::uint64_t seed);
/// A run id as 16 hex digits.
std::string runIdText(std::uint64_t run_id);

/// The DDS profiles file: `path` itself if it exists (absolute, or relative
/// to the working directory), else `path` under the repository this binary
/// was built from. nullopt if neither exists.
std::optional<std::string> resolveProfile(const std::string& path);
/// The profile_name of the first <participant> profile in the file text;
/// empty if there is none.
std::string firstParticipantProfile(const std::string& profile_file);

}  // namespace ugv
