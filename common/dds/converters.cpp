#include "common/dds/converters.hpp"

#include <stdexcept>
#include <string>

namespace ugv {
namespace {

void checkSlot(const ugv_msgs::PacketHeader& header, Slot payload_slot, const char* what) {
  if (header.generation_slot() != payload_slot) {
    throw std::invalid_argument(std::string(what) + ": header slot " +
                                std::to_string(header.generation_slot()) +
                                " differs from payload slot " + std::to_string(payload_slot));
  }
}

}  // namespace

void checkBound(std::size_t size, std::uint32_t bound, const char* what) {
  if (size > bound) {
    throw std::length_error(std::string(what) + ": " + std::to_string(size) +
                            " elements exceed the IDL bound " + std::to_string(bound));
  }
}

ugv_msgs::Input toMsg(const Input& input) {
  ugv_msgs::Input msg;
  msg.v(input.v);
  msg.omega(input.omega);
  return msg;
}

Input fromMsg(const ugv_msgs::Input& msg) { return Input{msg.v(), msg.omega()}; }

ugv_msgs::ObstacleState toMsg(const Obstacle& obstacle) {
  ugv_msgs::ObstacleState msg;
  msg.id(obstacle.id);
  msg.x(obstacle.x);
  msg.y(obstacle.y);
  msg.heading(obstacle.heading);
  msg.speed(obstacle.speed);
  msg.radius(obstacle.radius);
  return msg;
}

Obstacle fromMsg(const ugv_msgs::ObstacleState& msg) {
  return Obstacle{msg.id(), msg.x(), msg.y(), msg.heading(), msg.speed(), msg.radius()};
}

ugv_msgs::SensorPacket toMsg(const SensorReading& reading,
                             const ugv_msgs::PacketHeader& header) {
  checkSlot(header, reading.generation_slot, "SensorPacket");
  checkBound(reading.obstacles.size(), ugv_msgs::MAX_OBSTACLES, "SensorPacket.obstacles");
  ugv_msgs::SensorPacket msg;
  msg.header(header);
  msg.range(reading.measurement.range);
  msg.bearing(reading.measurement.bearing);
  msg.obstacles().reserve(reading.obstacles.size());
  for (const Obstacle& obstacle : reading.obstacles) msg.obstacles().push_back(toMsg(obstacle));
  return msg;
}

SensorReading fromMsg(const ugv_msgs::SensorPacket& msg) {
  SensorReading reading;
  reading.generation_slot = msg.header().generation_slot();
  reading.measurement = RangeBearing{msg.range(), msg.bearing()};
  reading.obstacles.reserve(msg.obstacles().size());
  for (const auto& obstacle : msg.obstacles()) reading.obstacles.push_back(fromMsg(obstacle));
  return reading;
}

ugv_msgs::ControlPacket toMsg(const ControlSequence& sequence,
                              const ugv_msgs::PacketHeader& header,
                              const SolverInfo& solver) {
  checkSlot(header, sequence.generation_slot, "ControlPacket");
  checkBound(sequence.inputs.size(), ugv_msgs::MAX_INPUTS, "ControlPacket.inputs");
  ugv_msgs::ControlPacket msg;
  msg.header(header);
  msg.inputs().reserve(sequence.inputs.size());
  for (const Input& input : sequence.inputs) msg.inputs().push_back(toMsg(input));
  msg.solve_time_ms(solver.solve_time_ms);
  msg.solver_status(solver.status);
  msg.iterations(solver.iterations);
  return msg;
}

ControlSequence fromMsg(const ugv_msgs::ControlPacket& msg) {
  ControlSequence sequence;
  sequence.generation_slot = msg.header().generation_slot();
  sequence.inputs.reserve(msg.inputs().size());
  for (const auto& input : msg.inputs()) sequence.inputs.push_back(fromMsg(input));
  return sequence;
}

SolverInfo solverInfo(const ugv_msgs::ControlPacket& msg) {
  return SolverInfo{msg.solve_time_ms(), msg.solver_status(), msg.iterations()};
}

}  // namespace ugv
