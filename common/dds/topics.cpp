#include "common/dds/topics.hpp"

#include <ugv_packetsPubSubTypes.h>
#include <ugv_telemetryPubSubTypes.h>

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

}  // namespace ugv
