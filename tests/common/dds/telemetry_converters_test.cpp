// Telemetry converters: every value through CDR and back bit for bit,
// absent values (no covariance, no reading yet) kept absent, bounds and a
// header of another slot refused.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <ugv_telemetryPubSubTypes.h>

#include "common/dds/packet_header.hpp"
#include "common/dds/telemetry_converters.hpp"

namespace ugv {
namespace {

template <typename PubSubType, typename Msg>
Msg throughCdr(const Msg& msg) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(const_cast<Msg*>(&msg))());
  EXPECT_TRUE(type.serialize(const_cast<Msg*>(&msg), &payload));
  Msg out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

void expectSamePose(const Pose& a, const Pose& b) {
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.theta, b.theta);
}

TEST(TelemetryConverters, PlantRoundTripsExactly) {
  PacketStamper stamper(42);
  PlantTelemetry t;
  t.record.slot = 17;
  t.record.time_s = 0.17;
  t.record.truth = Pose{0.1 + 0.2, std::nextafter(1.0, 2.0), -3.0};
  t.record.reference = Pose{1.0 / 3.0, 2.0, 0.5};
  t.record.applied = Input{0.9, -1.25};
  t.record.input_missing = true;
  t.obstacles = {Obstacle{3, 1.0, 2.0, 0.5, 0.2, 0.3}};
  t.deadline_misses = 5;
  const PlantTelemetry back = fromMsg(throughCdr<ugv_msgs::PlantTelemetryPubSubType>(toMsg(t, stamper.next(17), 0.01)));
  EXPECT_EQ(back.record.slot, 17);
  EXPECT_EQ(back.record.time_s, 0.17);
  expectSamePose(back.record.truth, t.record.truth);
  expectSamePose(back.record.reference, t.record.reference);
  EXPECT_EQ(back.record.applied.omega, -1.25);
  EXPECT_TRUE(back.record.input_missing);
  ASSERT_EQ(back.obstacles.size(), 1u);
  EXPECT_EQ(back.obstacles[0].id, 3);
  EXPECT_EQ(back.obstacles[0].radius, 0.3);
  EXPECT_EQ(back.deadline_misses, 5);
}

TEST(TelemetryConverters, ControllerRoundTripsExactlyAndKeepsAbsentValuesAbsent) {
  PacketStamper stamper(42);
  ControllerTelemetry t;
  t.record.slot = 8;
  t.record.estimate = Pose{1.0, 2.0, 0.1 + 0.2};
  t.record.sensor_age = 3;
  t.record.readings_delivered = 2;
  t.record.status = 1;
  t.record.status_name = "solved";
  t.record.iterations = 31;
  t.record.fallback = true;
  t.record.route = 2;
  t.record.compute_ms = 0.625;
  t.covariance = std::array<double, 9>{1, 2, 3, 4, 5, 6, 7, 8, 1.0 / 3.0};
  t.planned = {Pose{1, 2, 3}, Pose{4, 5, 6}};
  t.kept_clear = {Obstacle{1, 0.0, 1.0, 0.0, 0.0, 0.4}};
  t.safety_radius = 0.54;
  t.path_window = {Pose{7, 8, 9}};
  const ControllerTelemetry back =
      fromMsg(throughCdr<ugv_msgs::ControllerTelemetryPubSubType>(toMsg(t, stamper.next(8), 0.01)));
  expectSamePose(back.record.estimate, t.record.estimate);
  EXPECT_EQ(back.record.sensor_age, 3);
  EXPECT_EQ(back.record.status_name, "solved");
  EXPECT_EQ(back.record.iterations, 31);
  EXPECT_TRUE(back.record.fallback);
  EXPECT_EQ(back.record.route, 2);
  EXPECT_EQ(back.record.compute_ms, 0.625);
  ASSERT_TRUE(back.covariance.has_value());
  EXPECT_EQ((*back.covariance)[8], 1.0 / 3.0);
  ASSERT_EQ(back.planned.size(), 2u);
  expectSamePose(back.planned[1], Pose{4, 5, 6});
  ASSERT_EQ(back.kept_clear.size(), 1u);
  EXPECT_EQ(back.kept_clear[0].radius, 0.4);
  EXPECT_EQ(back.safety_radius, 0.54);
  ASSERT_EQ(back.path_window.size(), 1u);

  ControllerTelemetry bare;
  bare.record.slot = 0;
  const ControllerTelemetry bare_back = fromMsg(toMsg(bare, stamper.next(0), 0.01));
  EXPECT_FALSE(bare_back.covariance.has_value());
  EXPECT_FALSE(bare_back.record.sensor_age.has_value());
  EXPECT_FALSE(bare_back.deadline_misses.has_value());  // no count (lock-step) stays none, never 0
}

TEST(TelemetryConverters, LinkAndActuatorRoundTrip) {
  PacketStamper stamper(1);
  const LinkTelemetry link{false, LinkRecord{4, true, 2, 1, true}, 3L};
  const LinkTelemetry link_back = fromMsg(throughCdr<ugv_msgs::LinkTelemetryPubSubType>(toMsg(link, stamper.next(4), 0.01)));
  EXPECT_FALSE(link_back.sensor_to_controller);
  EXPECT_EQ(link_back.record.slot, 4);
  EXPECT_TRUE(link_back.record.dropped);
  EXPECT_EQ(link_back.record.delay, 2);
  EXPECT_EQ(link_back.record.delivered, 1);
  EXPECT_TRUE(link_back.record.rejected);
  EXPECT_EQ(link_back.deadline_misses, 3);

  const ActuatorTelemetry actuator{ActuatorRecord{6, Input{0.25, 0.5}, std::nullopt, true, 2}, 0L};
  const ActuatorTelemetry actuator_back =
      fromMsg(throughCdr<ugv_msgs::ActuatorTelemetryPubSubType>(toMsg(actuator, stamper.next(6), 0.01)));
  EXPECT_EQ(actuator_back.record.applied.v, 0.25);
  EXPECT_FALSE(actuator_back.record.control_age.has_value());
  EXPECT_TRUE(actuator_back.record.buffer_exhausted);
  EXPECT_EQ(actuator_back.record.sequences_delivered, 2);
  EXPECT_EQ(actuator_back.deadline_misses, 0);  // a count of 0 is one

  // Lock-step keeps no deadline count: none arrives as none.
  const LinkTelemetry uncounted_link{true, LinkRecord{4, false, 0, 1, false}, std::nullopt};
  EXPECT_FALSE(fromMsg(toMsg(uncounted_link, stamper.next(4), 0.01)).deadline_misses.has_value());
  const ActuatorTelemetry uncounted_actuator{ActuatorRecord{6, Input{}, std::nullopt, false, 0}, std::nullopt};
  EXPECT_FALSE(fromMsg(toMsg(uncounted_actuator, stamper.next(6), 0.01)).deadline_misses.has_value());
}

TEST(TelemetryConverters, RefuseAnotherSlotsHeaderAndOverlongSequences) {
  PacketStamper stamper(1);
  PlantTelemetry plant;
  plant.record.slot = 5;
  EXPECT_THROW(toMsg(plant, stamper.next(6), 0.01), std::invalid_argument);
  plant.obstacles.resize(ugv_msgs::MAX_OBSTACLES + 1, Obstacle{0, 0, 0, 0, 0, 1});
  EXPECT_THROW(toMsg(plant, stamper.next(5), 0.01), std::length_error);
  ControllerTelemetry controller;
  controller.record.status_name = std::string(65, 'x');
  EXPECT_THROW(toMsg(controller, stamper.next(0), 0.01), std::length_error);
}

}  // namespace
}  // namespace ugv
