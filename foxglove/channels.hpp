// The channels a run shows in Foxglove, live (ugv_monitor --foxglove) and in
// its recording (run.mcap): topic, schema name and JSON Schema of each, all
// JSON-encoded. The one table both the MCAP writer and the WebSocket server
// advertise; foxglove/encode.hpp writes their messages.
//
//   /ugv/true_pose       foxglove.PoseInFrame     the plant's true pose (ground truth)
//   /ugv/estimated_pose  foxglove.PoseInFrame     the controller's estimate
//   /tf                  foxglove.FrameTransform  world -> ugv (truth), world -> ugv_estimate
//   /ugv/scene           foxglove.SceneUpdate     obstacles, safety discs, reference,
//                                                 planned nodes, path window
//   /ugv/plant           ugv.PlantStatus          plottable: truth, reference, error, input
//   /ugv/controller      ugv.ControllerStatus     plottable: estimate, covariance, AoI,
//                                                 solve time, status, route
//   /ugv/link/s2c        ugv.LinkStatus           plottable: loss, delay of the S->C link
//   /ugv/link/c2a        ugv.LinkStatus           the same for C->A
//   /ugv/actuator        ugv.ActuatorStatus       plottable: applied input, AoI, buffer
//
// Every message carries its slot's time (foxglove/encode.hpp, slotTimeNs).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace ugv {

enum class FoxgloveChannel {
  kTruePose,
  kEstimatedPose,
  kTransforms,
  kScene,
  kPlant,
  kController,
  kS2cLink,
  kC2aLink,
  kActuator,
};

struct ChannelSpec {
  FoxgloveChannel id;
  std::string topic;
  std::string schema_name;
  std::string schema;  ///< JSON Schema (draft 2020-12) of the messages, as text
};

/// Every channel, in FoxgloveChannel order (channels()[i].id == i).
const std::vector<ChannelSpec>& foxgloveChannels();
inline const ChannelSpec& channelSpec(FoxgloveChannel id) { return foxgloveChannels()[static_cast<std::size_t>(id)]; }

/// Message and schema encodings of every channel.
inline constexpr const char* kMessageEncoding = "json";
inline constexpr const char* kSchemaEncoding = "jsonschema";
/// Frames of the scene: positions are in kWorldFrame (the beacon at the
/// origin); the vehicle's true pose is the frame kVehicleFrame, its estimate
/// kEstimateFrame.
inline constexpr const char* kWorldFrame = "world";
inline constexpr const char* kVehicleFrame = "ugv";
inline constexpr const char* kEstimateFrame = "ugv_estimate";

}  // namespace ugv
