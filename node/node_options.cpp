#include "node/node_options.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <regex>

#include "common/file_text.hpp"
#include "scenario/config_error.hpp"
#include "common/dds/packet_header.hpp"
#include "common/dds/security.hpp"
#include "node/profile_check.hpp"

namespace ugv {

void addNodeOptions(CLI::App& app, NodeOptions& options) {
  addScenarioOptions(app, options.scenario)->required();
  app.add_option("--domain", options.domain, "DDS domain of the run, 0..232")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--profile", options.profile,
                 "Fast DDS XML profiles file; looked up in the working directory, then in the source tree")
      ->capture_default_str();
  app.add_option("--profile-name", options.profile_name,
                 "Participant profile in that file (default: the file's first)");
  app.add_option("--out", options.out_dir, "Folder for this process's per-slot CSV and stats")->required();
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  app.add_option("--secure", options.secure_dir,
                 "DDS-Security: authenticate, authorise and encrypt with this role's identity and permissions "
                 "from a deploy/security/make_pki.sh folder");
}

ParticipantOptions participantOptions(const NodeOptions& options, const std::string& identity) {
  ParticipantOptions dds;
  const std::optional<std::string> profile = resolveProfile(options.profile);
  if (!profile) {
    throw ConfigError(options.profile, "--profile",
                      "an existing Fast DDS profiles file (looked in the working directory and in " +
                          std::string(UGV_REPO_ROOT) + ")");
  }
  dds.profile_file = *profile;
  checkDdsSetup(*profile);
  dds.profile_name = options.profile_name.empty() ? firstParticipantProfile(*profile) : options.profile_name;
  if (dds.profile_name.empty()) throw ConfigError(*profile, "--profile", "a file with a <participant> profile");
  dds.domain_id = options.domain;
  if (!options.secure_dir.empty()) {
    if (const std::optional<std::string> problem = secureProfileProblem(dds)) {
      throw ConfigError(dds.profile_file, "--secure", *problem);
    }
    dds.security = securityFilesFor(options.secure_dir, identity);
    if (const std::optional<std::string> problem = checkSecurityFiles(*dds.security)) {
      throw ConfigError(options.secure_dir, "--secure", "DDS-Security material of the " + identity + ": " +
                                                            *problem);
    }
  }
  return dds;
}

std::uint64_t scenarioRunId(const ScenarioConfig& config) { return runId(config.effective_yaml, config.seed); }

std::string runIdText(std::uint64_t run_id) { return fmt::format("{:016x}", run_id); }

std::optional<std::string> resolveProfile(const std::string& path) {
  namespace fs = std::filesystem;
  if (fs::is_regular_file(path)) return path;
  const fs::path in_tree = fs::path(UGV_REPO_ROOT) / path;
  if (fs::path(path).is_relative() && fs::is_regular_file(in_tree)) return in_tree.string();
  return std::nullopt;
}

std::string firstParticipantProfile(const std::string& profile_file) {
  const std::string text = readFileText(profile_file).value_or("");
  std::smatch match;
  if (std::regex_search(text, match, std::regex(R"re(<participant\s+profile_name\s*=\s*"([^"]+)")re"))) {
    return match[1].str();
  }
  return {};
}

}  // namespace ugv
