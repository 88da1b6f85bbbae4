// Which packet type travels on which DDS topic.
//
// Only the top-level packets of idl/ugv_packets.idl have a TopicTraits
// specialization; Writer<T>/Reader<T> refuse (at compile time) any other T.
// Each type has one default topic name, matching the data flow
//
//   sensor --SensorPacket--> channel --SensorFrame--> controller
//   controller --ControlPacket--> channel --ControlFrame--> actuator
//   actuator --AppliedInputPacket--> plant;   everyone <--PeerStatus--> everyone
//   plant, controller, channel, actuator --*Telemetry--> viewers (ugv_telemetry.idl)
//
// A different name can be passed to the Writer/Reader constructors (the
// tests do, to keep concurrent runs apart).
#pragma once

#include <ugv_packets.h>
#include <ugv_telemetry.h>

namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace ugv {

/// Fast DDS 2.9 headers declare their own nested `namespace dds`, so a global
/// `namespace dds = eprosima::fastdds::dds;` clashes; use this alias instead.
namespace fdds = eprosima::fastdds::dds;

/// Per-type facts: `kDefaultTopic` and `newType()`, which returns a new
/// fastddsgen type support object; ownership passes to the caller.
template <typename T>
struct TopicTraits;

template <>
struct TopicTraits<ugv_msgs::SensorPacket> {
  static constexpr const char* kDefaultTopic = "ugv/sensor_packets";
  static fdds::TopicDataType* newType();
};

template <>
struct TopicTraits<ugv_msgs::SensorFrame> {
  static constexpr const char* kDefaultTopic = "ugv/sensor_frames";
  static fdds::TopicDataType* newType();
};

template <>
struct TopicTraits<ugv_msgs::ControlPacket> {
  static constexpr const char* kDefaultTopic = "ugv/control_packets";
  static fdds::TopicDataType* newType();
};

template <>
struct TopicTraits<ugv_msgs::ControlFrame> {
  static constexpr const char* kDefaultTopic = "ugv/control_frames";
  static fdds::TopicDataType* newType();
};

template <>
struct TopicTraits<ugv_msgs::AppliedInputPacket> {
  static constexpr const char* kDefaultTopic = "ugv/applied_inputs";
  static fdds::TopicDataType* newType();
};

template <>
struct TopicTraits<ugv_msgs::PeerStatus> {
  static constexpr const char* kDefaultTopic = "ugv/peer_status";
  static fdds::TopicDataType* newType();
};

template <>
struct TopicTraits<ugv_msgs::PlantTelemetry> {
  static constexpr const char* kDefaultTopic = "ugv/telemetry/plant";
  static fdds::TopicDataType* newType();
};

template <>
struct TopicTraits<ugv_msgs::ControllerTelemetry> {
  static constexpr const char* kDefaultTopic = "ugv/telemetry/controller";
  static fdds::TopicDataType* newType();
};

template <>
struct TopicTraits<ugv_msgs::LinkTelemetry> {
  static constexpr const char* kDefaultTopic = "ugv/telemetry/links";
  static fdds::TopicDataType* newType();
};

template <>
struct TopicTraits<ugv_msgs::ActuatorTelemetry> {
  static constexpr const char* kDefaultTopic = "ugv/telemetry/actuator";
  static fdds::TopicDataType* newType();
};

}  // namespace ugv
