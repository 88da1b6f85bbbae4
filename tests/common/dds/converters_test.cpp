// Converters and headers: exact round trips, bounds, replay detection.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <ugv_packetsPubSubTypes.h>

#include "common/dds/converters.hpp"
#include "common/dds/packet_header.hpp"

namespace ugv {
namespace {

std::uint64_t bitsOf(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}

void expectSame(const Obstacle& a, const Obstacle& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(bitsOf(a.x), bitsOf(b.x));
  EXPECT_EQ(bitsOf(a.y), bitsOf(b.y));
  EXPECT_EQ(bitsOf(a.heading), bitsOf(b.heading));
  EXPECT_EQ(bitsOf(a.speed), bitsOf(b.speed));
  EXPECT_EQ(bitsOf(a.radius), bitsOf(b.radius));
}

SensorReading makeReading() {
  SensorReading reading;
  reading.generation_slot = -42;  // slots before the run start are legal
  reading.measurement = {-0.0, std::numeric_limits<double>::denorm_min()};
  for (int k = 0; k < 64; ++k) {
    reading.obstacles.push_back(Obstacle{k - 32, 1.0 / (k + 3), -1e300, std::nextafter(3.0, 4.0),
                                         0.1 * k, 0.5 + k});
  }
  return reading;
}

ControlSequence makeSequence() {
  ControlSequence sequence;
  sequence.generation_slot = std::numeric_limits<Slot>::max();
  for (int i = 0; i < 2000; ++i) sequence.inputs.push_back(Input{std::sin(i), -1.0 / (i + 1)});
  return sequence;
}

// Serializes with the fastddsgen type support and back, as the wire does.
template <typename PubSubType, typename Msg>
Msg throughCdr(const Msg& msg) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(const_cast<Msg*>(&msg), &payload));
  Msg out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

TEST(DdsConverters, SensorReadingRoundTripsExactly) {
  const SensorReading reading = makeReading();
  PacketStamper stamper(runId("scenario", 1));
  const auto msg = throughCdr<ugv_msgs::SensorPacketPubSubType>(
      toMsg(reading, stamper.next(reading.generation_slot)));
  const SensorReading back = fromMsg(msg);
  EXPECT_EQ(back.generation_slot, reading.generation_slot);
  EXPECT_EQ(bitsOf(back.measurement.range), bitsOf(reading.measurement.range));
  EXPECT_EQ(bitsOf(back.measurement.bearing), bitsOf(reading.measurement.bearing));
  ASSERT_EQ(back.obstacles.size(), reading.obstacles.size());
  for (std::size_t k = 0; k < reading.obstacles.size(); ++k) {
    expectSame(back.obstacles[k], reading.obstacles[k]);
  }
}

TEST(DdsConverters, ControlSequenceRoundTripsExactly) {
  const ControlSequence sequence = makeSequence();
  const SolverInfo solver{12.75, -3, 41};
  PacketStamper stamper(runId("scenario", 1));
  const auto msg = throughCdr<ugv_msgs::ControlPacketPubSubType>(
      toMsg(sequence, stamper.next(sequence.generation_slot), solver));
  const ControlSequence back = fromMsg(msg);
  EXPECT_EQ(back.generation_slot, sequence.generation_slot);
  ASSERT_EQ(back.inputs.size(), sequence.inputs.size());
  for (std::size_t i = 0; i < sequence.inputs.size(); ++i) {
    EXPECT_EQ(bitsOf(back.inputs[i].v), bitsOf(sequence.inputs[i].v));
    EXPECT_EQ(bitsOf(back.inputs[i].omega), bitsOf(sequence.inputs[i].omega));
  }
  const SolverInfo solver_back = solverInfo(msg);
  EXPECT_EQ(bitsOf(solver_back.solve_time_ms), bitsOf(solver.solve_time_ms));
  EXPECT_EQ(solver_back.status, solver.status);
  EXPECT_EQ(solver_back.iterations, solver.iterations);
}

TEST(DdsConverters, RejectSequencesBeyondTheIdlBounds) {
  PacketStamper stamper(1);
  SensorReading reading = makeReading();
  reading.obstacles.push_back(reading.obstacles.front());
  EXPECT_THROW(toMsg(reading, stamper.next(reading.generation_slot)), std::length_error);

  ControlSequence sequence = makeSequence();
  sequence.inputs.push_back(Input{});
  EXPECT_THROW(toMsg(sequence, stamper.next(sequence.generation_slot), SolverInfo{}),
               std::length_error);
}

TEST(DdsConverters, RejectAHeaderForAnotherSlot) {
  PacketStamper stamper(1);
  const SensorReading reading = makeReading();
  EXPECT_THROW(toMsg(reading, stamper.next(reading.generation_slot + 1)), std::invalid_argument);
}

TEST(DdsPacketHeader, StamperNumbersPacketsAndValidatorSpotsReplaysAndOtherRuns) {
  const std::uint64_t run = runId("scenario text", 99);
  EXPECT_EQ(run, runId("scenario text", 99));
  EXPECT_NE(run, runId("scenario text", 100));
  EXPECT_NE(run, runId("scenario text.", 99));

  PacketStamper stamper(run);
  const auto h0 = stamper.next(5);
  const auto h1 = stamper.next(5);
  EXPECT_EQ(h0.sequence_number(), 0u);
  EXPECT_EQ(h1.sequence_number(), 1u);
  EXPECT_EQ(h1.generation_slot(), 5);
  EXPECT_EQ(h1.run_id(), run);
  EXPECT_GT(h0.sender_stamp_ns(), 0);

  HeaderValidator validator(run);
  EXPECT_EQ(validator.check(h0), HeaderVerdict::kOk);
  EXPECT_EQ(validator.check(h0), HeaderVerdict::kReplay);
  EXPECT_EQ(validator.check(h1), HeaderVerdict::kOk);
  EXPECT_EQ(validator.check(h0), HeaderVerdict::kReplay);

  PacketStamper foreign(runId("scenario text", 100));
  const auto f = foreign.next(6);
  EXPECT_FALSE(validator.sameRun(f));
  EXPECT_EQ(validator.check(f), HeaderVerdict::kWrongRun);
  EXPECT_EQ(validator.check(stamper.next(7)), HeaderVerdict::kOk);  // gaps are fine
}

}  // namespace
}  // namespace ugv
