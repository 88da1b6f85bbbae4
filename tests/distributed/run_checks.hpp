// Whole-run checks shared by the distributed tests: ugv_sim's trajectory for
// a scenario, waiting for every role of a run then merging it, and a PKI.
#pragma once

#include <gtest/gtest.h>

#include "tests/distributed/harness.hpp"

namespace ugv::test {

/// ugv_sim's trajectory.csv for `name` with `sets` (its output in dir/sim).
inline std::string simTrajectory(const std::string& name, const std::vector<std::string>& sets,
                                 const std::string& dir) {
  std::vector<std::string> args = scenarioArgs(name, sets);
  args.insert(args.end(), {"--out", dir + "/sim", "--log-level", "warn"});
  EXPECT_EQ(runToEnd(binary("ugv_sim"), args, dir + "/sim.log"), 0);
  return readText(dir + "/sim/trajectory.csv");
}

/// Waits for every role of a run (each must exit `expected_exit`) and merges
/// it; false (with a message) if any process or the merge did otherwise.
inline ::testing::AssertionResult finishAndMerge(Children& children, const std::string& name,
                                                 const std::vector<std::string>& sets, const std::string& dir,
                                                 int expected_exit = 0) {
  for (const std::string& role : kRoles) {
    const std::optional<int> status = children.wait(role, std::chrono::seconds(60));
    if (status != expected_exit) {
      return ::testing::AssertionFailure() << "ugv_" << role << " exit " << (status ? *status : -1) << ":\n"
                                           << readText(dir + "/" + role + ".log");
    }
  }
  std::vector<std::string> args = scenarioArgs(name, sets);
  args.insert(args.end(), {"--run", dir});
  if (runToEnd(binary("ugv_merge"), args, dir + "/merge.log") != 0) {
    return ::testing::AssertionFailure() << "ugv_merge failed:\n" << readText(dir + "/merge.log");
  }
  return ::testing::AssertionSuccess();
}

/// A fresh PKI in `dir` (deploy/security/make_pki.sh); its log in dir.log.
inline void makePki(const std::string& dir, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args{std::string(UGV_SOURCE_DIR) + "/deploy/security/make_pki.sh", dir};
  args.insert(args.end(), extra.begin(), extra.end());
  ASSERT_EQ(runToEnd("/bin/bash", args, dir + ".log"), 0) << readText(dir + ".log");
}

}  // namespace ugv::test
