// What a receiver refuses and why, with the packet coming from its bound
// peer (the rogue test sees only the outer layers: run id and sender), and
// the exactness of the per-slot parts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "common/dds/converters.hpp"
#include "node/csv_part.hpp"
#include "node/packet_checks.hpp"
#include "node/run_parts.hpp"

namespace ugv {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::uint64_t kRun = 77;

PacketLimits limits() {
  PacketLimits l;
  l.run_id = kRun;
  l.obstacles = 2;
  l.sequence_length = 4;
  l.s2c_max_delay_slots = 5;
  l.c2a_max_delay_slots = 1;
  return l;
}

ugv_msgs::PacketHeader header(Slot slot, std::uint32_t sequence, std::uint64_t run = kRun) {
  ugv_msgs::PacketHeader h;
  h.generation_slot(slot);
  h.run_id(run);
  h.sequence_number(sequence);
  return h;
}

ugv_msgs::SensorPacket sensorPacket(Slot slot, std::uint32_t sequence) {
  SensorReading reading{slot, {3.0, 0.5}, {Obstacle{0, 1, 1, 0, 0, 0.2}, Obstacle{1, 2, 2, 1, 0.5, 0.3}}};
  return toMsg(reading, header(slot, sequence));
}

ugv_msgs::ControlPacket controlPacket(Slot slot, std::size_t length) {
  return toMsg(ControlSequence{slot, std::vector<Input>(length, Input{0.5, 0.1})}, header(slot, 0), SolverInfo{});
}

std::optional<Rejection> why(const std::optional<Finding>& f) {
  return f ? std::optional<Rejection>(f->why) : std::nullopt;
}

TEST(PacketGate, ChecksRunSenderReplayAndSlotInThatOrder) {
  PacketGate gate(kRun);
  EXPECT_EQ(why(gate.check(header(3, 0, kRun + 1), true, 3)), Rejection::kWrongRun);
  EXPECT_EQ(why(gate.check(header(3, 0), false, 3)), Rejection::kForeignSender);
  EXPECT_EQ(why(gate.check(header(3, 5), true, 3)), std::nullopt);
  EXPECT_EQ(why(gate.check(header(3, 5), true, 3)), Rejection::kReplay);  // duplicate
  EXPECT_EQ(why(gate.check(header(3, 4), true, 3)), Rejection::kReplay);  // older
  EXPECT_EQ(why(gate.check(header(2, 6), true, 3)), Rejection::kWrongSlot);  // stale
  EXPECT_EQ(why(gate.check(header(9, 7), true, 3)), Rejection::kWrongSlot);  // future
  EXPECT_EQ(why(gate.check(header(3, 8), true, 3)), std::nullopt);
}

TEST(PacketChecks, SensorPacketNeedsEveryObstacleAndFiniteValues) {
  ugv_msgs::SensorPacket packet = sensorPacket(4, 0);
  EXPECT_EQ(why(checkContent(packet, limits())), std::nullopt);
  packet.range(kNaN);
  EXPECT_EQ(why(checkContent(packet, limits())), Rejection::kBadValue);
  packet = sensorPacket(4, 0);
  packet.obstacles()[1].radius(-1.0);
  EXPECT_EQ(why(checkContent(packet, limits())), Rejection::kBadValue);
  packet.obstacles().pop_back();
  EXPECT_EQ(why(checkContent(packet, limits())), Rejection::kBadLength);
}

TEST(PacketChecks, ControlPacketNeedsTheHorizonLengthAndFiniteInputs) {
  EXPECT_EQ(why(checkContent(controlPacket(4, 4), limits())), std::nullopt);
  EXPECT_EQ(why(checkContent(controlPacket(4, 3), limits())), Rejection::kBadLength);
  EXPECT_EQ(why(checkContent(controlPacket(4, 0), limits())), Rejection::kBadLength);
  ugv_msgs::ControlPacket packet = controlPacket(4, 4);
  packet.inputs()[2].v(std::numeric_limits<double>::infinity());
  EXPECT_EQ(why(checkContent(packet, limits())), Rejection::kBadValue);
}

TEST(PacketChecks, AppliedInputNeedsFiniteValues) {
  ugv_msgs::AppliedInputPacket packet;
  packet.header(header(1, 0));
  packet.sequence_age(-1);
  EXPECT_EQ(why(checkContent(packet, limits())), std::nullopt);
  packet.omega(kNaN);
  EXPECT_EQ(why(checkContent(packet, limits())), Rejection::kBadValue);
}

TEST(PacketChecks, FrameKeepsGoodPacketsAndDropsBadOnesWithTheirReason) {
  ugv_msgs::SensorFrame frame;
  frame.header(header(10, 0));
  std::vector<std::pair<ugv_msgs::SensorPacket, double>> inner = {
      {sensorPacket(8, 1), 20.0},   // good: two slots late
      {sensorPacket(4, 2), 60.0},   // stale: beyond the 5-slot window
      {sensorPacket(11, 3), 0.0},   // from the future
      {sensorPacket(10, 4), kNaN},  // non-finite delay
      {sensorPacket(10, 5), 0.0},   // good
  };
  ugv_msgs::SensorPacket other_run = sensorPacket(9, 6);
  other_run.header().run_id(kRun + 1);
  inner.push_back({other_run, 10.0});
  ugv_msgs::SensorPacket nan_reading = sensorPacket(9, 7);
  nan_reading.bearing(kNaN);
  inner.push_back({nan_reading, 10.0});
  for (const auto& [packet, delay] : inner) {
    ugv_msgs::DelayedSensorPacket delayed;
    delayed.packet(packet);
    delayed.delay_ms(delay);
    frame.packets().push_back(delayed);
  }
  std::vector<Rejection> reported;
  const auto report = [&](const Finding& f) { reported.push_back(f.why); };
  EXPECT_EQ(why(sanitizeFrame(frame, 10, limits(), report)), std::nullopt);
  ASSERT_EQ(frame.packets().size(), 2u);
  EXPECT_EQ(frame.packets()[0].packet().header().sequence_number(), 1u);
  EXPECT_EQ(frame.packets()[1].packet().header().sequence_number(), 5u);
  EXPECT_EQ(reported, (std::vector<Rejection>{Rejection::kWrongSlot, Rejection::kWrongSlot, Rejection::kBadValue,
                                               Rejection::kWrongRun, Rejection::kBadValue}));

  frame.packets(std::vector<ugv_msgs::DelayedSensorPacket>(ugv_msgs::MAX_FRAME_PACKETS + 1));
  EXPECT_EQ(why(sanitizeFrame(frame, 10, limits(), report)), Rejection::kBadLength);
}

TEST(PacketChecks, ControlFrameUsesTheC2aWindowAndLength) {
  ugv_msgs::ControlFrame frame;
  frame.header(header(10, 0));
  for (const auto& packet : {controlPacket(9, 4), controlPacket(8, 4), controlPacket(10, 3)}) {
    ugv_msgs::DelayedControlPacket delayed;
    delayed.packet(packet);
    frame.packets().push_back(delayed);
  }
  std::vector<Rejection> reported;
  sanitizeFrame(frame, 10, limits(), [&](const Finding& f) { reported.push_back(f.why); });
  ASSERT_EQ(frame.packets().size(), 1u);
  EXPECT_EQ(frame.packets()[0].packet().header().generation_slot(), 9);
  EXPECT_EQ(reported, (std::vector<Rejection>{Rejection::kWrongSlot, Rejection::kBadLength}));
}

std::uint64_t bitsOf(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}

TEST(RunParts, RoundTripEveryValueExactlyAndIgnoreAPartialLastLine) {
  const std::string dir = "/tmp/ugv_parts_test_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::vector<double> awkward = {1.0 / 3.0, -0.0, std::numeric_limits<double>::denorm_min(),
                                       std::numeric_limits<double>::max(), 5e-324 * 3, -2.718281828459045};
  {
    PartWriter<ControllerPart> writer(dir, 1);
    for (std::size_t i = 0; i < awkward.size(); ++i) {
      ControllerPart part;
      part.slot = static_cast<Slot>(i);
      part.estimate = {awkward[i], -awkward[i], awkward[(i + 1) % awkward.size()]};
      if (i % 2 == 0) {
        part.meas_slot = static_cast<Slot>(i);
        part.meas_range = awkward[i];
        part.meas_bearing = -awkward[i];
      }
      part.status_name = "optimal";
      part.fallback = i == 3;
      writer.write(part);
    }
  }
  std::ofstream(dir + "/controller.csv", std::ios::app) << "6,0.5,0.";  // a row cut short
  bool truncated = false;
  const std::vector<ControllerPart> parts = readPart<ControllerPart>(dir, &truncated);
  EXPECT_TRUE(truncated);
  ASSERT_EQ(parts.size(), awkward.size());
  for (std::size_t i = 0; i < parts.size(); ++i) {
    EXPECT_EQ(bitsOf(parts[i].estimate.x), bitsOf(awkward[i]));
    EXPECT_EQ(bitsOf(parts[i].estimate.y), bitsOf(-awkward[i]));
    EXPECT_EQ(parts[i].meas_slot.has_value(), i % 2 == 0);
    if (parts[i].meas_range) {
      EXPECT_EQ(bitsOf(*parts[i].meas_range), bitsOf(awkward[i]));
    }
    EXPECT_EQ(parts[i].fallback, i == 3);
    EXPECT_EQ(parts[i].status_name, "optimal");
  }
  EXPECT_THROW(csv::format(std::string("a,b")), std::invalid_argument);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ugv
