// What a receiver checks in every packet before it is used (the header and
// the content separately), shared by the four processes.
//
// Header (PacketGate), in this order: run id; written by the participant
// bound to the producing duty (see peers.hpp); sequence number above that
// sender's last one (HeaderValidator, so no duplicate or replay); generated
// for the slot expected now.
// Content: lengths as the scenario implies (all obstacles, control sequences
// of the controller's length) and finite, in-range values. Packets delivered
// inside a frame keep their sender's header: they must be of this run and
// generated within the link's delay window (in real time widened by
// kMaxLateSlots, slot_clock.hpp); bad ones are removed from the
// frame (and reported), the frame itself still marks its slot.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>

#include <ugv_packets.h>

#include "scenario/scenario_config.hpp"
#include "common/dds/packet_header.hpp"
#include "node/rejections.hpp"

namespace ugv {

/// What the scenario implies about valid packets.
struct PacketLimits {
  std::uint64_t run_id = 0;
  std::size_t obstacles = 0;        ///< every SensorPacket carries all of them
  std::size_t sequence_length = 0;  ///< inputs in every ControlPacket
  int s2c_max_delay_slots = 0;
  int c2a_max_delay_slots = 0;
};

PacketLimits packetLimits(const ScenarioConfig& config, std::uint64_t run_id);

/// Length of the control sequences the scenario's controller sends.
std::size_t controlSequenceLength(const ScenarioConfig& config);

/// Header checks of one inbound topic (one producer).
class PacketGate {
 public:
  explicit PacketGate(std::uint64_t run_id) : validator_(run_id) {}

  /// The reason to refuse a packet with `header`, or nullopt to accept it.
  /// `from_producer`: written by the participant bound to the producer.
  std::optional<Finding> check(const ugv_msgs::PacketHeader& header, bool from_producer, Slot expected_slot);

 private:
  HeaderValidator validator_;
};

/// Reports a refused packet found inside a frame.
using InnerReport = std::function<void(const Finding&)>;

std::optional<Finding> checkContent(const ugv_msgs::SensorPacket& packet, const PacketLimits& limits);
std::optional<Finding> checkContent(const ugv_msgs::ControlPacket& packet, const PacketLimits& limits);
std::optional<Finding> checkContent(const ugv_msgs::AppliedInputPacket& packet, const PacketLimits& limits);

/// A frame for slot k: refuses one with more than MAX_FRAME_PACKETS packets;
/// removes (and reports) every packet of another run, generated outside
/// [k - max delay, k], with a non-finite delay, or failing checkContent.
std::optional<Finding> sanitizeFrame(ugv_msgs::SensorFrame& frame, Slot k, const PacketLimits& limits,
                                     const InnerReport& report);
std::optional<Finding> sanitizeFrame(ugv_msgs::ControlFrame& frame, Slot k, const PacketLimits& limits,
                                     const InnerReport& report);

}  // namespace ugv
