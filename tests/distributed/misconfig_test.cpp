// Mistakes end fast, with exit 2 and one line naming what is wrong: every
// executable's bad command-line arguments, a DDS profile whose whitelist
// matches no interface of this host, an unfilled template,
// ROS_DISCOVERY_SERVER set, an --out folder of another run, run.* keys
// ugv_sim would not honour, and a host started with another configuration
// than its peers (named at start-up, not a start-up timeout). Time is bounded loosely (5 s, for a 2 s target:
// these processes share 2 cores with other tests); none of these cases gets
// as far as creating a DDS participant.
#include <gtest/gtest.h>

#include <stdlib.h>

#include <fstream>
#include <regex>

#include "node/node_options.hpp"
#include "node/node_stats.hpp"
#include "tests/distributed/harness.hpp"

namespace ugv {
namespace {

using namespace std::chrono_literals;

const std::vector<std::string> kExecutables = {"ugv_sim", "ugv_merge", "ugv_sensor", "ugv_channel",
                                               "ugv_controller", "ugv_actuator"};

/// Valid arguments of `exe` for a circle run into `dir`.
std::vector<std::string> validArgs(const std::string& exe, const std::string& dir) {
  std::vector<std::string> args = test::scenarioArgs("circle", {});
  args.insert(args.end(), {exe == "ugv_merge" ? "--run" : "--out", dir});
  return args;
}

/// Runs `exe` with `args`; expects exit 2 within 5 s, with `fragment` in its
/// output. Returns the output.
std::string expectConfigError(const std::string& exe, const std::vector<std::string>& args,
                              const std::string& fragment, const std::string& dir) {
  const std::string log = dir + "/" + exe + ".log";
  const auto begin = std::chrono::steady_clock::now();
  const int status = test::runToEnd(test::binary(exe), args, log, 30s);
  const auto took = std::chrono::steady_clock::now() - begin;
  const std::string output = test::readText(log);
  EXPECT_EQ(status, 2) << exe << ":\n" << output;
  EXPECT_LT(took, 5s) << exe << " took " << std::chrono::duration<double>(took).count() << " s";
  EXPECT_NE(output.find(fragment), std::string::npos) << exe << ": no '" << fragment << "' in:\n" << output;
  long lines = 0;
  for (char c : output) lines += c == '\n' ? 1 : 0;
  EXPECT_EQ(lines, 1) << exe << " should say what is wrong in one line:\n" << output;
  return output;
}

TEST(Misconfig, EveryExecutableRefusesAnUnknownOption) {
  const std::string dir = test::freshDir("misconfig_unknown");
  for (const std::string& exe : kExecutables) {
    std::vector<std::string> args = validArgs(exe, dir);
    args.push_back("--bogus");
    expectConfigError(exe, args, "--bogus", dir);
  }
}

TEST(Misconfig, EveryExecutableRefusesABadValueAndAMissingArgument) {
  const std::string dir = test::freshDir("misconfig_value");
  for (const std::string& exe : kExecutables) {
    std::vector<std::string> args = validArgs(exe, dir);
    args.insert(args.end(), {"--seed", "seven"});
    expectConfigError(exe, args, "--seed", dir);
    expectConfigError(exe, {"--config"}, "--config", dir);
  }
  std::vector<std::string> args = validArgs("ugv_controller", dir);
  args.insert(args.end(), {"--domain", "300"});
  expectConfigError("ugv_controller", args, "--domain", dir);
  args = validArgs("ugv_channel", dir);
  args.insert(args.end(), {"--link", "s2a"});
  expectConfigError("ugv_channel", args, "--link", dir);
  expectConfigError("ugv_merge", validArgs("ugv_merge", dir + "/missing"), "--run", dir);
  expectConfigError("ugv_actuator", validArgs("ugv_actuator", "/proc/no_such_folder"), "--out", dir);
}

/// `dir`/name: the loopback profile with every 127.0.0.1 replaced by `address`.
std::string loopbackProfileAt(const std::string& dir, const std::string& address) {
  const std::string text = test::readText(std::string(UGV_SOURCE_DIR) + "/deploy/profiles/loopback.xml");
  const std::string path = dir + "/profile_" + address + ".xml";
  std::ofstream(path) << std::regex_replace(text, std::regex(R"(127\.0\.0\.1)"), address);
  return path;
}

TEST(Misconfig, AProfileWhoseWhitelistMatchesNoInterfaceNamesTheAddress) {
  const std::string dir = test::freshDir("misconfig_whitelist");
  // 127.0.0.2 routes to lo, but no interface has it as its address.
  std::vector<std::string> args = validArgs("ugv_sensor", dir);
  args.insert(args.end(), {"--profile", loopbackProfileAt(dir, "127.0.0.2")});
  expectConfigError("ugv_sensor", args, "127.0.0.2 is not on any of its interfaces", dir);
}

TEST(Misconfig, AnUnfilledTemplateNamesThePlaceholder) {
  const std::string dir = test::freshDir("misconfig_template");
  std::vector<std::string> args = validArgs("ugv_controller", dir);
  args.insert(args.end(), {"--profile", "deploy/profiles/multihost.xml"});
  expectConfigError("ugv_controller", args, "@HOST_IP@", dir);
}

TEST(Misconfig, RosDiscoveryServerIsRefused) {
  const std::string dir = test::freshDir("misconfig_discovery");
  ::setenv("ROS_DISCOVERY_SERVER", "127.0.0.1:11811", 1);
  expectConfigError("ugv_actuator", validArgs("ugv_actuator", dir), "ROS_DISCOVERY_SERVER", dir);
  ::unsetenv("ROS_DISCOVERY_SERVER");
}

TEST(Misconfig, AnOutFolderOfAnotherRunIsRefused) {
  const std::string dir = test::freshDir("misconfig_other_run");
  NodeStats other;
  other.role = "sensor";
  other.run_id = "0123456789abcdef";
  writeNodeStats(dir, other);
  expectConfigError("ugv_channel", validArgs("ugv_channel", dir), "is of run 0123456789abcdef", dir);
}

TEST(Misconfig, UgvSimRefusesRunKeysItDoesNotHonour) {
  const std::string dir = test::freshDir("misconfig_sim_run");
  std::vector<std::string> args = validArgs("ugv_sim", dir);
  args.insert(args.end(), {"--set", "run.mode=realtime"});
  expectConfigError("ugv_sim", args, "run.mode", dir);
  args = validArgs("ugv_sim", dir);
  args.insert(args.end(), {"--set", "run.peer_timeout_s=5"});
  expectConfigError("ugv_sim", args, "run.peer_timeout_s", dir);
  const std::string realtime = dir + "/realtime.yaml";
  std::ofstream(realtime) << test::readText(test::scenario("circle")) << "\nrun: {mode: realtime}\n";
  expectConfigError("ugv_sim", {"--config", realtime, "--out", dir}, "run.mode", dir);
  // A peer timeout shorter than the heartbeats allow is a configuration error too.
  args = validArgs("ugv_sensor", dir);
  args.insert(args.end(), {"--set", "run.peer_timeout_s=0.1"});
  expectConfigError("ugv_sensor", args, "run.peer_timeout_s", dir);
}

TEST(Misconfig, AHostWithAnotherSeedIsNamedAtStartUp) {
  // The most common multi-host mistake: one host started with another seed.
  // Every process hears a run id not its own, with the configuration
  // digests that say where: each ends at once with exit 2 (not the start-up
  // timeout, 30 s, blaming silence), naming the roles, run ids and "seed".
  const std::string dir = test::freshDir("misconfig_seed");
  const int domain = test::claimDomain();
  const std::string ours = runIdText(scenarioRunId(loadScenario(ScenarioArgs{{test::scenario("circle")}, {}, {}})));
  const std::string theirs = runIdText(scenarioRunId(loadScenario(ScenarioArgs{{test::scenario("circle")}, {}, 7})));
  test::Children children;
  for (const std::string& role : test::kRoles) {
    std::vector<std::string> args = test::scenarioArgs("circle", {});
    args.insert(args.end(), {"--domain", std::to_string(domain), "--out", dir + "/" + role});
    if (role == "actuator") args.insert(args.end(), {"--seed", "7"});
    children.launch(role, test::binary("ugv_" + role), args, dir + "/" + role + ".log");
  }
  for (const std::string& role : test::kRoles) {
    const std::string log = dir + "/" + role + ".log";
    EXPECT_EQ(children.wait(role, 20s), 2) << role << ":\n" << test::readText(log);
    const NodeStats stats = readNodeStats(dir + "/" + role + "/" + role + ".stats.yaml");
    EXPECT_EQ(stats.exit_code, 2) << role;
    EXPECT_NE(stats.outcome.find("top-level keys that differ: seed)"), std::string::npos) << role << ": " << stats.outcome;
    if (role == "actuator") {
      // The others may end before it heard all three: at least one is named.
      EXPECT_NE(stats.outcome.find(" runs run " + ours), std::string::npos) << stats.outcome;
      EXPECT_NE(stats.outcome.find("this run, " + theirs + ", is the one of: actuator"), std::string::npos) << stats.outcome;
    } else {
      EXPECT_NE(stats.outcome.find("the actuator runs run " + theirs), std::string::npos) << role << ": " << stats.outcome;
    }
  }
}

}  // namespace
}  // namespace ugv
