// Conversions between the wire types of idl/ugv_packets.idl (ugv_msgs::*)
// and the algorithm types of common/types.hpp. Lossless: every field is
// copied bit for bit, so fromMsg(toMsg(x, header)) == x.
//
// toMsg() throws std::length_error when a sequence exceeds its IDL bound
// (Fast DDS would otherwise fail the write, or fail at the reader) and
// std::invalid_argument when the header's generation slot disagrees with the
// payload's, so a packet can never carry two different slots.
#pragma once

#include <cstdint>

#include <ugv_packets.h>

#include "common/types.hpp"

namespace ugv {

/// What the controller reports about the solve that produced a sequence.
struct SolverInfo {
  double solve_time_ms = 0.0;     ///< wall time of the solve; informational
  std::int32_t status = 0;        ///< the solver's own result code
  std::int32_t iterations = 0;    ///< iterations used
};

/// Throws std::length_error naming `what` if size > bound.
void checkBound(std::size_t size, std::uint32_t bound, const char* what);

ugv_msgs::Input toMsg(const Input& input);
Input fromMsg(const ugv_msgs::Input& msg);

ugv_msgs::ObstacleState toMsg(const Obstacle& obstacle);
Obstacle fromMsg(const ugv_msgs::ObstacleState& msg);

/// `header` as made by PacketStamper::next(reading.generation_slot).
ugv_msgs::SensorPacket toMsg(const SensorReading& reading,
                             const ugv_msgs::PacketHeader& header);
SensorReading fromMsg(const ugv_msgs::SensorPacket& msg);

/// `header` as made by PacketStamper::next(sequence.generation_slot).
ugv_msgs::ControlPacket toMsg(const ControlSequence& sequence,
                              const ugv_msgs::PacketHeader& header,
                              const SolverInfo& solver);
ControlSequence fromMsg(const ugv_msgs::ControlPacket& msg);
SolverInfo solverInfo(const ugv_msgs::ControlPacket& msg);

}  // namespace ugv
