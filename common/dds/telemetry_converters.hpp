// Conversions between the telemetry topics of idl/ugv_telemetry.idl and the
// structs of common/telemetry.hpp. Lossless, as converters.hpp: every
// value the viewers get is the one the process had, bit for bit
// (fromMsg(toMsg(t, header, ts)) == t, with deadline_misses known).
// toMsg() throws std::length_error when a sequence exceeds its IDL bound
// and std::invalid_argument when the header's slot is not the record's.
#pragma once

#include <ugv_telemetry.h>

#include "common/telemetry.hpp"

namespace ugv {

/// Each: `header` as made by PacketStamper::next(record.slot); `ts_s` the
/// slot length; a missing deadline_misses is sent as 0.
ugv_msgs::PlantTelemetry toMsg(const PlantTelemetry& t, const ugv_msgs::PacketHeader& header, double ts_s);
ugv_msgs::ControllerTelemetry toMsg(const ControllerTelemetry& t, const ugv_msgs::PacketHeader& header, double ts_s);
ugv_msgs::LinkTelemetry toMsg(const LinkTelemetry& t, const ugv_msgs::PacketHeader& header, double ts_s);
ugv_msgs::ActuatorTelemetry toMsg(const ActuatorTelemetry& t, const ugv_msgs::PacketHeader& header, double ts_s);

PlantTelemetry fromMsg(const ugv_msgs::PlantTelemetry& msg);
ControllerTelemetry fromMsg(const ugv_msgs::ControllerTelemetry& msg);
LinkTelemetry fromMsg(const ugv_msgs::LinkTelemetry& msg);
ActuatorTelemetry fromMsg(const ugv_msgs::ActuatorTelemetry& msg);

}  // namespace ugv
