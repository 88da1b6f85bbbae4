// ugv_merge's conclusions from the processes' real-time figures: the network
// figures of a link are its two hops' sums, and a run is degraded exactly
// when a process's miss fraction is over the threshold or a part has no row
// for some slot.
#include <gtest/gtest.h>

#include "node/realtime_summary.hpp"

namespace ugv {
namespace {

NodeStats process(const std::string& role, std::map<std::string, double> figures) {
  NodeStats stats;
  stats.role = role;
  stats.figures = std::move(figures);
  return stats;
}

TEST(RealtimeSummary, ALinksNetworkFiguresAreItsTwoHops) {
  const std::vector<NodeStats> stats = {
      process("channel", {{"sensor_to_channel_network_dropped", 7}, {"sensor_to_channel_network_late", 2},
                          {"controller_to_channel_network_dropped", 1}}),
      process("controller", {{"channel_to_controller_network_dropped", 3}, {"channel_to_controller_network_late", 1}}),
      process("actuator", {{"channel_to_actuator_network_dropped", 5}, {"channel_to_actuator_network_late", 4}}),
      process("sensor", {{"actuator_to_plant_network_dropped", 100}})};  // on neither link
  const LinkNetwork s2c = linkNetwork(stats, Duty::kSensor);
  EXPECT_EQ(s2c.dropped, 10);
  EXPECT_EQ(s2c.late, 3);
  const LinkNetwork c2a = linkNetwork(stats, Duty::kController);
  EXPECT_EQ(c2a.dropped, 6);
  EXPECT_EQ(c2a.late, 4);
}

TEST(RealtimeSummary, DegradedWhenAProcessMissesMoreThanTheThreshold) {
  const std::vector<NodeStats> fine = {process("sensor", {{"deadline_miss_fraction", 0.01}}),
                                       process("controller", {{"deadline_miss_fraction", 0.0}})};
  EXPECT_FALSE(judgeRealtime(fine, 0.01).degraded);  // at the threshold is not over it
  EXPECT_TRUE(judgeRealtime(fine, 0.01).reason.empty());
  const std::vector<NodeStats> bad = {process("sensor", {{"deadline_miss_fraction", 0.5}}),
                                      process("channel", {{"deadline_miss_fraction", 0.02}})};
  const RealtimeVerdict verdict = judgeRealtime(bad, 0.01);
  EXPECT_TRUE(verdict.degraded);
  EXPECT_EQ(verdict.reason,
            "sensor missed 50.00 % of its deadlines; channel missed 2.00 % of its deadlines "
            "(run.max_deadline_miss_fraction 1.00 %)");
}

TEST(RealtimeSummary, DegradedWhenAPartHasNoRowsForSomeSlots) {
  const std::vector<NodeStats> fine = {process("sensor", {{"deadline_miss_fraction", 0.0}})};
  // Parts with every row: not degraded.
  EXPECT_FALSE(judgeRealtime(fine, 0.01, {{"sensor", {}}, {"controller", {}}}).degraded);
  // A controller that joined at slot 89 and was down again for 200..299.
  const RealtimeVerdict absent = judgeRealtime(fine, 0.01, {{"sensor", {}}, {"controller", {{0, 88}, {200, 299}}}});
  EXPECT_TRUE(absent.degraded);
  EXPECT_EQ(absent.reason, "controller has no rows for 189 slots (0..88, 200..299: it joined late)");
  // Both reasons, misses first.
  const std::vector<NodeStats> missing = {process("channel", {{"deadline_miss_fraction", 0.02}})};
  const RealtimeVerdict both = judgeRealtime(missing, 0.01, {{"actuator", {{4000, 4000}}}});
  EXPECT_TRUE(both.degraded);
  EXPECT_EQ(both.reason,
            "channel missed 2.00 % of its deadlines (run.max_deadline_miss_fraction 1.00 %); "
            "actuator has no rows for 1 slots (4000..4000)");
}

}  // namespace
}  // namespace ugv
