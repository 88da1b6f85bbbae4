// Two participants in one process talking over the loopback profile.
#include <gtest/gtest.h>

#include <thread>

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "common/dds/endpoints.hpp"
#include "common/dds/packet_header.hpp"
#include "dds_test_support.hpp"

namespace ugv {
namespace {

using namespace std::chrono_literals;
using test::loopbackOptions;
using test::testDomain;
using test::uniqueTopic;

std::uint64_t bitsOf(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}

// Packet i: every field distinct per packet, including awkward doubles.
ugv_msgs::SensorPacket makePacket(PacketStamper& stamper, int i) {
  ugv_msgs::SensorPacket packet;
  packet.header(stamper.next(1000 + i));
  packet.range(i == 0 ? -0.0 : 1.0 / 3.0 * i);
  packet.bearing(i == 1 ? std::numeric_limits<double>::denorm_min() : -std::acos(-1.0) + 0.01 * i);
  for (int k = 0; k < i % 7; ++k) {
    ugv_msgs::ObstacleState obstacle;
    obstacle.id(i * 100 + k);
    obstacle.x(std::nextafter(static_cast<double>(i), 1e9));
    obstacle.y(-1e-300 * (k + 1));
    obstacle.heading(0.1 * k - i);
    obstacle.speed(i == 2 ? std::numeric_limits<double>::max() : 0.5 * k);
    obstacle.radius(0.25 + k);
    packet.obstacles().push_back(obstacle);
  }
  return packet;
}

void expectSamePacket(const ugv_msgs::SensorPacket& sent, const ugv_msgs::SensorPacket& got) {
  EXPECT_EQ(got.header().generation_slot(), sent.header().generation_slot());
  EXPECT_EQ(got.header().sender_stamp_ns(), sent.header().sender_stamp_ns());
  EXPECT_EQ(got.header().run_id(), sent.header().run_id());
  EXPECT_EQ(got.header().sequence_number(), sent.header().sequence_number());
  EXPECT_EQ(bitsOf(got.range()), bitsOf(sent.range()));
  EXPECT_EQ(bitsOf(got.bearing()), bitsOf(sent.bearing()));
  ASSERT_EQ(got.obstacles().size(), sent.obstacles().size());
  for (std::size_t k = 0; k < sent.obstacles().size(); ++k) {
    const auto& a = sent.obstacles()[k];
    const auto& b = got.obstacles()[k];
    EXPECT_EQ(b.id(), a.id());
    EXPECT_EQ(bitsOf(b.x()), bitsOf(a.x()));
    EXPECT_EQ(bitsOf(b.y()), bitsOf(a.y()));
    EXPECT_EQ(bitsOf(b.heading()), bitsOf(a.heading()));
    EXPECT_EQ(bitsOf(b.speed()), bitsOf(a.speed()));
    EXPECT_EQ(bitsOf(b.radius()), bitsOf(a.radius()));
  }
}

// Takes samples until `count` arrived or `timeout` passed.
template <typename T>
std::vector<T> receive(Reader<T>& reader, std::size_t count, std::chrono::milliseconds timeout) {
  std::vector<T> received;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (received.size() < count && std::chrono::steady_clock::now() < deadline) {
    if (!reader.waitForData(50ms)) continue;
    for (auto& sample : reader.takeAll()) received.push_back(std::move(sample));
  }
  return received;
}

TEST(DdsExchange, HundredSensorPacketsArriveReliablyInOrderIntact) {
  DdsParticipant sender(loopbackOptions(testDomain()));
  DdsParticipant receiver(loopbackOptions(testDomain()));
  const std::string topic = uniqueTopic("sensor_packets");
  Writer<ugv_msgs::SensorPacket> writer(sender, topic);
  Reader<ugv_msgs::SensorPacket> reader(receiver, topic);

  const MatchStatus writer_matched = writer.waitForMatched(1, 5s);
  ASSERT_TRUE(writer_matched) << writer_matched.missing;
  const MatchStatus reader_matched = reader.waitForMatched(1, 5s);
  ASSERT_TRUE(reader_matched) << reader_matched.missing;

  PacketStamper stamper(runId("exchange test", 7));
  std::vector<ugv_msgs::SensorPacket> sent;
  for (int i = 0; i < 100; ++i) {
    sent.push_back(makePacket(stamper, i));
    ASSERT_TRUE(writer.write(sent.back())) << "write " << i;
  }
  EXPECT_TRUE(writer.waitForAcknowledgments(5s));

  const auto received = receive(reader, sent.size(), 5s);
  ASSERT_EQ(received.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    SCOPED_TRACE("packet " + std::to_string(i));
    expectSamePacket(sent[i], received[i]);
  }
  EXPECT_TRUE(reader.takeAll().empty());
}

TEST(DdsExchange, ABestEffortObserverThatNeverTakesHoldsNoWriterBack) {
  // A reliable reader that never takes would fill its history of 2 and stop
  // acknowledging: the writer's history of 4 would fill and write() fail
  // after max_blocking_time. A best-effort one is never waited for.
  DdsParticipant sender(loopbackOptions(testDomain()));
  DdsParticipant observer(loopbackOptions(testDomain()));
  const std::string topic = uniqueTopic("observed_packets");
  WriterOptions small;
  small.max_samples = 4;
  small.max_blocking_time = std::chrono::milliseconds(200);
  Writer<ugv_msgs::SensorPacket> writer(sender, topic, small);
  ReaderOptions watching;
  watching.max_samples = 2;
  watching.delivery = Delivery::kLatestOnly;
  Reader<ugv_msgs::SensorPacket> reader(observer, topic, watching);
  ASSERT_TRUE(writer.waitForMatched(1, 5s));
  ASSERT_TRUE(reader.waitForMatched(1, 5s));
  PacketStamper stamper(runId("observer test", 1));
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(writer.write(makePacket(stamper, i))) << "write " << i;
  EXPECT_TRUE(writer.waitForAcknowledgments(1s));
  // Best effort is not acknowledged: give the last samples time to arrive
  // (at most 2 s), then take what the history kept.
  std::this_thread::sleep_for(300ms);
  auto taken = reader.takeAll();
  for (int wait = 0; taken.empty() && wait < 17; ++wait) {
    std::this_thread::sleep_for(100ms);
    taken = reader.takeAll();
  }
  EXPECT_GE(taken.size(), 1u);  // it does receive
  EXPECT_LE(taken.size(), 2u);  // what its history holds
}

TEST(DdsIsolation, ParticipantsInDifferentDomainsDoNotMatch) {
  const int domain = testDomain();
  const int other_domain = domain + 1;  // testDomain() <= 231
  DdsParticipant sender(loopbackOptions(domain));
  DdsParticipant same_domain(loopbackOptions(domain));
  DdsParticipant other(loopbackOptions(other_domain));
  const std::string topic = uniqueTopic("isolation");
  Writer<ugv_msgs::PeerStatus> writer(sender, topic);
  Reader<ugv_msgs::PeerStatus> local_reader(same_domain, topic);
  Reader<ugv_msgs::PeerStatus> foreign_reader(other, topic);

  // Control: discovery works at all, so the negative result below means
  // something.
  const MatchStatus first = writer.waitForMatched(1, 5s);
  ASSERT_TRUE(first) << first.missing;

  const MatchStatus second = writer.waitForMatched(2, 2s);
  EXPECT_FALSE(second);
  EXPECT_EQ(second.matched, 1);
  EXPECT_EQ(second.wanted, 2);
  EXPECT_NE(second.missing.find("domain " + std::to_string(domain)), std::string::npos)
      << second.missing;
  EXPECT_NE(second.missing.find("1 of 2 readers missing"), std::string::npos)
      << second.missing;
  EXPECT_EQ(foreign_reader.matchedWriters(), 0);
  EXPECT_EQ(local_reader.matchedWriters(), 1);
}

TEST(DdsParticipant, ReportsWhatIsWrongWithItsOptions) {
  ParticipantOptions missing_file = loopbackOptions(testDomain());
  missing_file.profile_file += ".absent";
  EXPECT_THROW({ DdsParticipant p(missing_file); }, std::runtime_error);

  ParticipantOptions missing_profile = loopbackOptions(testDomain());
  missing_profile.profile_name = "no_such_profile";
  try {
    DdsParticipant p(missing_profile);
    FAIL() << "created a participant from a missing profile";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_profile"), std::string::npos) << e.what();
  }

  ParticipantOptions unfilled_template = loopbackOptions(testDomain());
  unfilled_template.profile_file = test::profilePath("multihost.xml");
  unfilled_template.profile_name = "ugv_multihost";
  try {
    DdsParticipant p(unfilled_template);
    FAIL() << "created a participant from the unfilled multihost template";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("@HOST_IP@"), std::string::npos) << e.what();
  }

  ParticipantOptions bad_domain = loopbackOptions(233);
  EXPECT_THROW({ DdsParticipant p(bad_domain); }, std::runtime_error);
}

}  // namespace
}  // namespace ugv
