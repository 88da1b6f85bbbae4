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

#include <optional>
#include <string>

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
namespace detail {
/// The CDR bytes of `sample` as the type support `new_type()` makes puts it
/// on the wire.
std::string serializeWith(fdds::TopicDataType* (*new_type)(), void* sample);
/// Fills `sample` from CDR bytes; false if they do not parse.
bool deserializeWith(fdds::TopicDataType* (*new_type)(), const std::string& bytes, void* sample);
}  // namespace detail

/// A packet as the bytes DDS sends (its CDR encoding), and back: what a
/// lock-step process records of the inputs it took (node/input_journal.hpp).
template <typename T>
std::string toCdr(const T& sample) {
  T copy = sample;  // the type support takes a non-const sample
  return detail::serializeWith(&TopicTraits<T>::newType, &copy);
}

/// nullopt if `bytes` are not a T's encoding.
template <typename T>
std::optional<T> fromCdr(const std::string& bytes) {
  T sample;
  if (!detail::deserializeWith(&TopicTraits<T>::newType, bytes, &sample)) return std::nullopt;
  return sample;
}

}  // namespace ugv
