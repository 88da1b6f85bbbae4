// ugv_monitor against a live real-time run: one snapshot names the four
// roles and shows the slot topics at about 100 Hz (Ts = 10 ms); the run it
// watched still finishes cleanly. In an empty domain it says it heard
// nothing. Rates are bounded loosely (two shared cores): 60-140 Hz.
#include <gtest/gtest.h>

#include <regex>

#include "tests/distributed/harness.hpp"

namespace ugv {
namespace {

using namespace std::chrono_literals;
using test::Children;

/// The rate ugv_monitor printed for `topic`, or -1.
double rateOf(const std::string& output, const std::string& topic) {
  std::smatch match;
  if (!std::regex_search(output, match, std::regex(topic + R"(\s+([0-9.]+) Hz)"))) return -1.0;
  return std::stod(match[1].str());
}

TEST(RealtimeMonitor, NamesTheFourRolesAndSeesTheSlotTopicsAtAHundredHertz) {
  const std::string dir = test::freshDir("monitor");
  const std::vector<std::string> sets = {"run.mode=realtime", "duration_s=8"};
  const int domain = test::claimDomain();
  Children children;
  test::startRoles(children, test::kRoles, "circle", sets, domain, dir);
  const auto deadline = std::chrono::steady_clock::now() + 40s;
  while (test::rowsIn(dir + "/actuator.csv") < 150 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_GE(test::rowsIn(dir + "/actuator.csv"), 150) << "the run did not get going";
  const std::string log = dir + "/monitor.log";
  ASSERT_EQ(test::runToEnd(test::binary("ugv_monitor"),
                           {"--domain", std::to_string(domain), "--once", "--config", test::scenario("circle")}, log,
                           30s),
            0)
      << test::readText(log);
  const std::string output = test::readText(log);
  for (const std::string& role : test::kRoles) {
    EXPECT_TRUE(std::regex_search(output, std::regex("\\n  " + role + R"(\s+[0-9a-f]{24}\s+RUNNING)"))) << output;
  }
  for (const char* topic : {"ugv/sensor_packets", "ugv/sensor_frames", "ugv/control_packets", "ugv/control_frames",
                            "ugv/applied_inputs"}) {
    const double rate = rateOf(output, topic);
    EXPECT_GT(rate, 60.0) << topic << "\n" << output;
    EXPECT_LT(rate, 140.0) << topic << "\n" << output;
  }
  EXPECT_NE(output.find("m (beacon reading vs reference"), std::string::npos) << output;
  for (const std::string& role : test::kRoles) {
    EXPECT_EQ(children.wait(role, 40s), 0) << role << ":\n" << test::readText(dir + "/" + role + ".log");
  }
}

TEST(RealtimeMonitor, SaysSoWhenNothingIsHeard) {
  const std::string dir = test::freshDir("monitor_empty");
  const std::string log = dir + "/monitor.log";
  EXPECT_EQ(test::runToEnd(test::binary("ugv_monitor"),
                           {"--domain", std::to_string(test::claimDomain()), "--once", "--listen-s", "0.5"}, log, 30s),
            1);
  EXPECT_NE(test::readText(log).find("nothing heard in DDS domain"), std::string::npos) << test::readText(log);
}

}  // namespace
}  // namespace ugv
