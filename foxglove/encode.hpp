// The messages of a slot's telemetry (common/telemetry.hpp) on the
// channels of foxglove/channels.hpp, JSON-encoded as their schemas say;
// log time = the slot's time (slotTimeNs). Used alike by run.mcap and the
// live server, so both carry the same bytes for the same slot.
//
//   plant       /ugv/true_pose, /tf (world -> ugv), /ugv/scene (the obstacles
//               "obstacle/<id>", the reference, the vehicle), /ugv/plant
//   controller  /ugv/estimated_pose, /tf (world -> ugv_estimate), /ugv/scene
//               ("safety_discs": each kept-clear disc grown by the safety
//               radius, "estimate", "planned_nodes", "path_window"), /ugv/controller
//   link        /ugv/link/s2c or /ugv/link/c2a
//   actuator    /ugv/actuator
//
// Doubles are written in shortest round-trip form, so a value read back
// equals the one in trajectory.csv bit for bit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "foxglove/channels.hpp"
#include "common/telemetry.hpp"

namespace ugv {

/// Slot k's start in nanoseconds of run time, k * round(Ts in ns): the log
/// time of every message of slot k, so plots line up with trajectory.csv's t_s.
std::int64_t slotTimeNs(Slot k, double ts_s);

struct FoxgloveMessage {
  FoxgloveChannel channel;
  std::int64_t log_time_ns = 0;
  std::string data;  ///< JSON text
};

/// Each appends the messages of one role's slot to `out`; `ts_s` is the slot length.
void encodeTelemetry(const PlantTelemetry& plant, double ts_s, std::vector<FoxgloveMessage>& out);
void encodeTelemetry(const ControllerTelemetry& controller, double ts_s, std::vector<FoxgloveMessage>& out);
void encodeTelemetry(const LinkTelemetry& link, double ts_s, std::vector<FoxgloveMessage>& out);
void encodeTelemetry(const ActuatorTelemetry& actuator, double ts_s, std::vector<FoxgloveMessage>& out);

}  // namespace ugv
