// A rogue participant on the run's domain, there before the run starts and
// knowing its run id, floods every topic while a lock-step run is going: NaNs, wrong lengths, stale and
// future slots, oversized frames, verbatim replays of the run's own packets,
// packets of another run and claims to be the controller on the sensor's
// status topic. The run must still equal ugv_sim, and the processes must
// have counted what they refused. (A claim on the controller's own topic
// contests the role and ends the run: contest_test.cpp.) (That each kind is refused for its own reason when it comes
// from the bound peer is checked in packet_checks_test.cpp.)
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <limits>

#include "common/dds/endpoints.hpp"
#include "node/node_options.hpp"
#include "node/node_stats.hpp"
#include "tests/distributed/harness.hpp"
#include "tests/distributed/status_watch.hpp"

namespace ugv {
namespace {

using namespace std::chrono_literals;
using test::Children;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class Rogue {
 public:
  Rogue(int domain, std::uint64_t run_id) : participant_(test::loopbackParticipant(domain)), run_id_(run_id) {}

  /// Waits until every role of the run announced RUNNING.
  bool waitUntilRunning(std::chrono::seconds timeout) { return status_in_.waitUntilRunning(timeout); }

  /// Waits until the run's readers have acknowledged every bad sample. Fast
  /// DDS 2.9.1 can deadlock a writer whose matched reader leaves while its
  /// flow controller's thread still sends (seen here: the test hung when the
  /// run's processes exited mid-flood; fixed upstream after 2.9,
  /// eProsima/Fast-DDS#5432), so the run must not end while any is pending.
  bool quiesce(std::chrono::milliseconds timeout) {
    bool acknowledged = true;
    for (const detail::WriterBase* writer : std::initializer_list<const detail::WriterBase*>{
             &sensor_out_, &frame_out_, &control_out_, &control_frame_out_, &applied_out_, &status_out_}) {
      acknowledged = writer->waitForAcknowledgments(timeout) && acknowledged;
    }
    return acknowledged;
  }

  /// One round of bad packets on every topic.
  void attack() {
    // Verbatim replays of the run's own packets (not of the rogue's: it
    // reads its own writes too).
    for (auto& captured : control_in_.takeAllWithSenders()) {
      if (captured.sender.sameParticipant(participant_.id())) continue;
      slot_ = std::max<Slot>(slot_, captured.sample.header().generation_slot());
      control_out_.write(captured.sample);
    }
    for (auto& captured : frame_in_.takeAllWithSenders()) {
      if (!captured.sender.sameParticipant(participant_.id())) frame_out_.write(captured.sample);
    }
    status_in_.takeAll();

    for (const Slot slot : {slot_, slot_ - 50, slot_ + 50}) {
      for (const std::uint64_t run : {run_id_, run_id_ ^ 1}) {
        const ugv_msgs::PacketHeader h = header(slot, run);
        ugv_msgs::SensorPacket sensor;
        sensor.header(h);
        sensor.range(kNaN);
        sensor_out_.write(sensor);  // NaN, and no obstacles
        ugv_msgs::ControlPacket control;
        control.header(h);
        control.inputs(std::vector<ugv_msgs::Input>(3));  // wrong length
        control_out_.write(control);
        control.inputs(std::vector<ugv_msgs::Input>(100));
        control.inputs()[7].omega(kNaN);
        control_out_.write(control);
        ugv_msgs::SensorFrame frame;
        frame.header(h);
        ugv_msgs::DelayedSensorPacket delayed;
        delayed.packet(sensor);
        frame.packets(std::vector<ugv_msgs::DelayedSensorPacket>(40, delayed));  // over the bound
        frame_out_.write(frame);
        ugv_msgs::ControlFrame control_frame;
        control_frame.header(h);
        ugv_msgs::DelayedControlPacket delayed_control;
        delayed_control.packet(control);
        control_frame.packets({delayed_control});
        control_frame_out_.write(control_frame);
        ugv_msgs::AppliedInputPacket applied;
        applied.header(h);
        applied.v(kNaN);
        applied_out_.write(applied);
        ugv_msgs::PeerStatus claim = test::claimOf("controller", run, h.sequence_number());
        status_out_.write(claim);
      }
    }
  }

 private:
  ugv_msgs::PacketHeader header(Slot slot, std::uint64_t run) {
    ugv_msgs::PacketHeader h;
    h.generation_slot(slot);
    h.run_id(run);
    h.sequence_number(sequence_++ % 3 == 0 ? 0 : 4000000000U);  // both ends of the range
    return h;
  }

  DdsParticipant participant_;
  std::uint64_t run_id_;
  Slot slot_ = 0;
  std::uint32_t sequence_ = 0;
  WriterOptions fast_{std::chrono::milliseconds(20)};
  Writer<ugv_msgs::SensorPacket> sensor_out_{participant_, fast_};
  Writer<ugv_msgs::SensorFrame> frame_out_{participant_, fast_};
  Writer<ugv_msgs::ControlPacket> control_out_{participant_, fast_};
  Writer<ugv_msgs::ControlFrame> control_frame_out_{participant_, fast_};
  Writer<ugv_msgs::AppliedInputPacket> applied_out_{participant_, fast_};
  Writer<ugv_msgs::PeerStatus> status_out_{participant_, statusTopic("sensor"), fast_};
  Reader<ugv_msgs::ControlPacket> control_in_{participant_};
  Reader<ugv_msgs::SensorFrame> frame_in_{participant_};
  test::StatusWatch status_in_{participant_};
};

TEST(Rogue, FloodedRunStillEqualsSimAndCountsWhatItRefused) {
  const std::string dir = test::freshDir("rogue");
  const std::vector<std::string> sets = {"duration_s=10"};
  const int domain = test::claimDomain();
  // The rogue's endpoints are there from the start, so they match every
  // process's before its peers' do: start-up must wait for the right peers.
  ScenarioArgs args{{test::scenario("circle")}, sets, std::nullopt};
  Rogue rogue(domain, scenarioRunId(loadScenario(args)));
  Children children;
  test::startRoles(children, test::kRoles, "circle", sets, domain, dir);
  ASSERT_TRUE(rogue.waitUntilRunning(30s));
  // Attack until slot 900 of the 1000, or a minute; then every bad sample is
  // let through to its readers while the run's last tenth goes on.
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  int rounds = 0;
  while (test::rowsIn(dir + "/actuator.csv") < 900 && std::chrono::steady_clock::now() < deadline) {
    rogue.attack();
    ++rounds;
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_GT(rounds, 10) << "the run was over before the rogue got going";
  EXPECT_TRUE(rogue.quiesce(5000ms)) << "the run's readers did not acknowledge the rogue's samples";
  for (const std::string& role : test::kRoles) {
    ASSERT_EQ(children.wait(role, 60s), 0) << test::readText(dir + "/" + role + ".log");
  }
  std::vector<std::string> sim = test::scenarioArgs("circle", sets);
  sim.insert(sim.end(), {"--out", dir + "/sim", "--log-level", "warn"});
  ASSERT_EQ(test::runToEnd(test::binary("ugv_sim"), sim, dir + "/sim.log"), 0);
  std::vector<std::string> merge = test::scenarioArgs("circle", sets);
  merge.insert(merge.end(), {"--run", dir});
  ASSERT_EQ(test::runToEnd(test::binary("ugv_merge"), merge, dir + "/merge.log"), 0);
  EXPECT_TRUE(test::readText(dir + "/trajectory.csv") == test::readText(dir + "/sim/trajectory.csv"))
      << "the rogue changed the run";

  std::map<std::string, long> by_reason;
  for (const std::string& role : test::kRoles) {
    const NodeStats stats = readNodeStats(dir + "/" + role + ".stats.yaml");
    EXPECT_GT(totalRejected(stats), 0) << role;
    for (const auto& [topic, reasons] : stats.rejected) {
      for (const auto& [reason, count] : reasons) by_reason[reason] += count;
    }
  }
  EXPECT_GT(by_reason["wrong_run"], 0);
  EXPECT_GT(by_reason["foreign_sender"], 0);
  EXPECT_GT(by_reason["not_permitted"], 0);
  EXPECT_NE(test::readText(dir + "/metrics.yaml").find("rejected_packets: "), std::string::npos);
}

}  // namespace
}  // namespace ugv
