// The command line every distributed process shares (its scenario part is
// scenario/scenario_args.hpp), the scenario's run id, and where the DDS
// profile is.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/dds/participant.hpp"
#include "scenario/scenario_args.hpp"

namespace ugv {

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

/// Adds the scenario options and --domain, --profile, --profile-name, --out,
/// --log-level, --secure.
void addNodeOptions(CLI::App& app, NodeOptions& options);

/// The run id of a scenario: runId() of its effective configuration (every
/// key as in force, the seed included). Processes whose configurations
/// differ in any value never accept each other's packets; the same
/// configuration given as layers, with --set or as a run's config.yaml is
/// the same run.
std::uint64_t scenarioRunId(const ScenarioConfig& config);
/// The DDS participant of `options` (profile looked up with
/// resolveProfile(), domain, and with --secure the material of `identity`, a
/// certificate of deploy/security/make_pki.sh). Throws ConfigError naming
/// the file and the problem, so that bad material fails before DDS does.
ParticipantOptions participantOptions(const NodeOptions& options, const std::string& identity);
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
