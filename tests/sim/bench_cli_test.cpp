// The benchmarks' command line (bench/bench_scenario.hpp), as every other
// executable's: --help prints the usage and exits 0 without running
// anything; a bad argument or scenario is one line on stderr and exit 2.
// No timing is looked at: wall-clock figures are never assertions.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "tests/sim/cli_support.hpp"

namespace {

using namespace ugv::test;

const std::string kBenches[] = {std::string(UGV_BINARY_DIR) + "/bench/mpc_solve_bench",
                                std::string(UGV_BINARY_DIR) + "/bench/route_plan_bench"};

TEST(BenchCli, HelpPrintsTheUsageAndRunsNothing) {
  for (const std::string& bench : kBenches) {
    const Outcome outcome = runProgram(bench, "--help");
    EXPECT_EQ(outcome.exit_code, 0) << bench << "\n" << outcome.output;
    EXPECT_NE(outcome.output.find("Usage"), std::string::npos) << outcome.output;
    EXPECT_NE(outcome.output.find("SCENARIO.yaml"), std::string::npos) << outcome.output;
  }
}

TEST(BenchCli, MisuseExitsTwoWithOneLine) {
  struct Case {
    std::string args, must_mention;
  } cases[] = {
      {"", "arguments is required"},
      {"--bogus " + kScenarios + "circle.yaml", "--bogus"},
      {"/no/such/file.yaml", "/no/such/file.yaml"},
      {kScenarios + "circle.yaml controller.mpc.horizon=5", "controller.mpc.horizon"},
  };
  for (const std::string& bench : kBenches) {
    for (const Case& c : cases) {
      const Outcome outcome = runProgram(bench, c.args);
      EXPECT_EQ(outcome.exit_code, 2) << bench << " " << c.args << "\n" << outcome.output;
      EXPECT_NE(outcome.output.find(c.must_mention), std::string::npos) << outcome.output;
      EXPECT_EQ(std::count(outcome.output.begin(), outcome.output.end(), '\n'), 1) << outcome.output;
    }
  }
}

}  // namespace
