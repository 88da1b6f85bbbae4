#include "common/dds/topics.hpp"

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <ugv_packetsPubSubTypes.h>
#include <ugv_telemetryPubSubTypes.h>

#include <cstring>
#include <memory>
#include <stdexcept>

namespace ugv {

fdds::TopicDataType* TopicTraits<ugv_msgs::SensorPacket>::newType() {
  return new ugv_msgs::SensorPacketPubSubType();
}

fdds::TopicDataType* TopicTraits<ugv_msgs::SensorFrame>::newType() {
  return new ugv_msgs::SensorFramePubSubType();
}

fdds::TopicDataType* TopicTraits<ugv_msgs::ControlPacket>::newType() {
  return new ugv_msgs::ControlPacketPubSubType();
}

fdds::TopicDataType* TopicTraits<ugv_msgs::ControlFrame>::newType() {
  return new ugv_msgs::ControlFramePubSubType();
}

fdds::TopicDataType* TopicTraits<ugv_msgs::AppliedInputPacket>::newType() {
  return new ugv_msgs::AppliedInputPacketPubSubType();
}

fdds::TopicDataType* TopicTraits<ugv_msgs::PeerStatus>::newType() {
  return new ugv_msgs::PeerStatusPubSubType();
}

fdds::TopicDataType* TopicTraits<ugv_msgs::PlantTelemetry>::newType() {
  return new ugv_msgs::PlantTelemetryPubSubType();
}

fdds::TopicDataType* TopicTraits<ugv_msgs::ControllerTelemetry>::newType() {
  return new ugv_msgs::ControllerTelemetryPubSubType();
}

fdds::TopicDataType* TopicTraits<ugv_msgs::LinkTelemetry>::newType() {
  return new ugv_msgs::LinkTelemetryPubSubType();
}

fdds::TopicDataType* TopicTraits<ugv_msgs::ActuatorTelemetry>::newType() {
  return new ugv_msgs::ActuatorTelemetryPubSubType();
}
namespace detail {

std::string serializeWith(fdds::TopicDataType* (*new_type)(), void* sample) {
  const std::unique_ptr<fdds::TopicDataType> type(new_type());
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type->getSerializedSizeProvider(sample)());
  if (!type->serialize(sample, &payload)) throw std::runtime_error("cannot serialize a " + std::string(type->getName()));
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

bool deserializeWith(fdds::TopicDataType* (*new_type)(), const std::string& bytes, void* sample) {
  const std::unique_ptr<fdds::TopicDataType> type(new_type());
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  try {
    return type->deserialize(&payload, sample);
  } catch (const std::exception&) {  // fastcdr throws on bytes that run short
    return false;
  }
}

}  // namespace detail

}  // namespace ugv
