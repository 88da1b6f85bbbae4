#include "node/packet_checks.hpp"

#include <cmath>
#include <string>

#include "common/validity.hpp"
#include "common/dds/converters.hpp"
#include "node/slot_clock.hpp"

namespace ugv {

PacketLimits packetLimits(const ScenarioConfig& config, std::uint64_t run_id) {
  PacketLimits limits;
  limits.run_id = run_id;
  limits.obstacles = config.obstacles.size();
  limits.sequence_length = controlSequenceLength(config);
  const int late = config.run.mode == RunMode::kRealtime ? static_cast<int>(kMaxLateSlots) : 0;
  limits.s2c_max_delay_slots = config.sensor_to_controller.max_delay_slots + late;
  limits.c2a_max_delay_slots = config.controller_to_actuator.max_delay_slots + late;
  return limits;
}

std::size_t controlSequenceLength(const ScenarioConfig& config) {
  const ControllerConfig& c = config.controller;
  switch (c.algorithm) {
    case ControllerAlgorithm::kMpc:
    case ControllerAlgorithm::kMpcBasic:
    case ControllerAlgorithm::kMpcBasicGuided: return static_cast<std::size_t>(c.mpc.problem.horizon_slots);
    case ControllerAlgorithm::kPid: return static_cast<std::size_t>(c.pid.sequence_length);
    case ControllerAlgorithm::kLqr: return static_cast<std::size_t>(c.lqr.horizon_slots);
  }
  return 0;
}

std::optional<Finding> PacketGate::check(const ugv_msgs::PacketHeader& header, bool from_producer,
                                         Slot expected_slot) {
  const std::string packet = "packet for slot " + std::to_string(header.generation_slot()) +
                             " (sequence number " + std::to_string(header.sequence_number()) + ")";
  if (!validator_.sameRun(header)) return Finding{Rejection::kWrongRun, packet + " of another run"};
  if (!from_producer) return Finding{Rejection::kForeignSender, packet + " from an unexpected participant"};
  if (validator_.check(header) != HeaderVerdict::kOk) {
    return Finding{Rejection::kReplay, packet + ": sequence number not above the sender's last"};
  }
  if (header.generation_slot() != expected_slot) {
    return Finding{Rejection::kWrongSlot, packet + " while at slot " + std::to_string(expected_slot)};
  }
  return std::nullopt;
}

namespace {

Finding badLength(const char* what, std::size_t got, std::size_t expected) {
  return Finding{Rejection::kBadLength,
                 std::string(what) + ": " + std::to_string(got) + " instead of " + std::to_string(expected)};
}

template <typename Frame>
std::optional<Finding> sanitize(Frame& frame, Slot k, int max_delay_slots, const PacketLimits& limits,
                                const InnerReport& report) {
  if (frame.packets().size() > ugv_msgs::MAX_FRAME_PACKETS) {
    return badLength("packets in a frame (at most)", frame.packets().size(), ugv_msgs::MAX_FRAME_PACKETS);
  }
  auto& packets = frame.packets();
  for (auto it = packets.begin(); it != packets.end();) {
    const auto& header = it->packet().header();
    std::optional<Finding> finding;
    if (header.run_id() != limits.run_id) {
      finding = Finding{Rejection::kWrongRun, "delivered packet of another run"};
    } else if (header.generation_slot() > k || header.generation_slot() < k - max_delay_slots) {
      finding = Finding{Rejection::kWrongSlot, "delivered packet of slot " +
                                                   std::to_string(header.generation_slot()) + " at slot " +
                                                   std::to_string(k)};
    } else if (!std::isfinite(it->delay_ms()) || it->delay_ms() < 0.0) {
      finding = Finding{Rejection::kBadValue, "delivered packet with delay " + std::to_string(it->delay_ms())};
    } else {
      finding = checkContent(it->packet(), limits);
    }
    if (finding) {
      report(*finding);
      it = packets.erase(it);
    } else {
      ++it;
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<Finding> checkContent(const ugv_msgs::SensorPacket& packet, const PacketLimits& limits) {
  if (packet.obstacles().size() != limits.obstacles) {
    return badLength("obstacles", packet.obstacles().size(), limits.obstacles);
  }
  if (!isValidReading(fromMsg(packet))) {
    return Finding{Rejection::kBadValue, "non-finite reading or invalid obstacle"};
  }
  return std::nullopt;
}

std::optional<Finding> checkContent(const ugv_msgs::ControlPacket& packet, const PacketLimits& limits) {
  if (packet.inputs().size() != limits.sequence_length) {
    return badLength("inputs", packet.inputs().size(), limits.sequence_length);
  }
  if (!isValidControlSequence(fromMsg(packet)) || !std::isfinite(packet.solve_time_ms())) {
    return Finding{Rejection::kBadValue, "non-finite input or solve time"};
  }
  return std::nullopt;
}

std::optional<Finding> checkContent(const ugv_msgs::AppliedInputPacket& packet, const PacketLimits&) {
  if (!std::isfinite(packet.v()) || !std::isfinite(packet.omega()) || packet.sequence_age() < -1) {
    return Finding{Rejection::kBadValue, "non-finite input or negative age"};
  }
  return std::nullopt;
}

std::optional<Finding> sanitizeFrame(ugv_msgs::SensorFrame& frame, Slot k, const PacketLimits& limits,
                                     const InnerReport& report) {
  return sanitize(frame, k, limits.s2c_max_delay_slots, limits, report);
}

std::optional<Finding> sanitizeFrame(ugv_msgs::ControlFrame& frame, Slot k, const PacketLimits& limits,
                                     const InnerReport& report) {
  return sanitize(frame, k, limits.c2a_max_delay_slots, limits, report);
}

}  // namespace ugv
