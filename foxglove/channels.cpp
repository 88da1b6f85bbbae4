#include "foxglove/channels.hpp"

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <utility>

namespace ugv {
namespace {

using nlohmann::json;

json number() { return {{"type", "number"}}; }
json integer() { return {{"type", "integer"}}; }
json boolean() { return {{"type", "boolean"}}; }
json text() { return {{"type", "string"}}; }
/// A value that is absent at some slots (no reading accepted yet, a lost packet).
json nullable(json of) {
  of["type"] = json::array({of["type"], "null"});
  return of;
}
json arrayOf(json items) { return {{"type", "array"}, {"items", std::move(items)}}; }

/// An object with these properties, all of them required.
json object(std::initializer_list<std::pair<const char*, json>> properties) {
  json o = {{"type", "object"}, {"properties", json::object()}, {"required", json::array()}};
  for (const auto& [name, schema] : properties) {
    o["properties"][name] = schema;
    o["required"].push_back(name);
  }
  return o;
}

json time() { return object({{"sec", integer()}, {"nsec", integer()}}); }
json vector3() { return object({{"x", number()}, {"y", number()}, {"z", number()}}); }
json quaternion() { return object({{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}}); }
json pose() { return object({{"position", vector3()}, {"orientation", quaternion()}}); }
json color() { return object({{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}}); }

json poseInFrame() { return object({{"timestamp", time()}, {"frame_id", text()}, {"pose", pose()}}); }

json frameTransform() {
  return object({{"timestamp", time()},
                 {"parent_frame_id", text()},
                 {"child_frame_id", text()},
                 {"translation", vector3()},
                 {"rotation", quaternion()}});
}

/// foxglove.SceneUpdate with the primitives the scene uses (arrows,
/// spheres, cylinders, lines); the others are empty arrays.
json sceneUpdate() {
  const json arrow = object({{"pose", pose()},
                             {"shaft_length", number()},
                             {"shaft_diameter", number()},
                             {"head_length", number()},
                             {"head_diameter", number()},
                             {"color", color()}});
  const json sphere = object({{"pose", pose()}, {"size", vector3()}, {"color", color()}});
  const json cylinder = object({{"pose", pose()},
                                {"size", vector3()},
                                {"bottom_scale", number()},
                                {"top_scale", number()},
                                {"color", color()}});
  const json line = object({{"type", integer()},
                            {"pose", pose()},
                            {"thickness", number()},
                            {"scale_invariant", boolean()},
                            {"points", arrayOf(vector3())},
                            {"color", color()},
                            {"colors", arrayOf(color())},
                            {"indices", arrayOf(integer())}});
  const json unused = arrayOf({{"type", "object"}});
  const json entity = object({{"timestamp", time()},
                              {"frame_id", text()},
                              {"id", text()},
                              {"lifetime", time()},
                              {"frame_locked", boolean()},
                              {"metadata", arrayOf(object({{"key", text()}, {"value", text()}}))},
                              {"arrows", arrayOf(arrow)},
                              {"cubes", unused},
                              {"spheres", arrayOf(sphere)},
                              {"cylinders", arrayOf(cylinder)},
                              {"lines", arrayOf(line)},
                              {"triangles", unused},
                              {"texts", unused},
                              {"models", unused}});
  const json deletion = object({{"timestamp", time()}, {"type", integer()}, {"id", text()}});
  return object({{"deletions", arrayOf(deletion)}, {"entities", arrayOf(entity)}});
}

json plantStatus() {
  return object({{"slot", integer()},
                 {"t_s", number()},
                 {"x", number()},
                 {"y", number()},
                 {"theta", number()},
                 {"ref_x", number()},
                 {"ref_y", number()},
                 {"ref_theta", number()},
                 {"position_error_m", number()},
                 {"v", number()},
                 {"omega", number()},
                 {"input_missing", boolean()},
                 {"deadline_misses", nullable(integer())}});
}

json controllerStatus() {
  return object({{"slot", integer()},
                 {"est_x", number()},
                 {"est_y", number()},
                 {"est_theta", number()},
                 {"covariance", nullable(arrayOf(number()))},
                 {"std_x_m", nullable(number())},
                 {"std_y_m", nullable(number())},
                 {"std_theta_rad", nullable(number())},
                 {"aoi_s2c_slots", nullable(integer())},
                 {"readings_delivered", integer()},
                 {"solve_ms", number()},
                 {"iterations", integer()},
                 {"status", integer()},
                 {"status_name", text()},
                 {"fallback", boolean()},
                 {"route", integer()},
                 {"planned_nodes", integer()},
                 {"path_window_slots", integer()},
                 {"deadline_misses", nullable(integer())}});
}

json linkStatus() {
  return object({{"slot", integer()},
                 {"lost", boolean()},
                 {"delay_slots", nullable(integer())},
                 {"delay_ms", nullable(number())},
                 {"delivered", integer()},
                 {"rejected", boolean()},
                 {"deadline_misses", nullable(integer())}});
}

json actuatorStatus() {
  return object({{"slot", integer()},
                 {"v", number()},
                 {"omega", number()},
                 {"aoi_c2a_slots", nullable(integer())},
                 {"buffer_exhausted", boolean()},
                 {"sequences_delivered", integer()},
                 {"deadline_misses", nullable(integer())}});
}

ChannelSpec spec(FoxgloveChannel id, const char* topic, const char* schema_name, const json& schema) {
  json titled = schema;
  titled["title"] = schema_name;
  titled["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  return ChannelSpec{id, topic, schema_name, titled.dump()};
}

}  // namespace

const std::vector<ChannelSpec>& foxgloveChannels() {
  static const std::vector<ChannelSpec> channels = {
      spec(FoxgloveChannel::kTruePose, "/ugv/true_pose", "foxglove.PoseInFrame", poseInFrame()),
      spec(FoxgloveChannel::kEstimatedPose, "/ugv/estimated_pose", "foxglove.PoseInFrame", poseInFrame()),
      spec(FoxgloveChannel::kTransforms, "/tf", "foxglove.FrameTransform", frameTransform()),
      spec(FoxgloveChannel::kScene, "/ugv/scene", "foxglove.SceneUpdate", sceneUpdate()),
      spec(FoxgloveChannel::kPlant, "/ugv/plant", "ugv.PlantStatus", plantStatus()),
      spec(FoxgloveChannel::kController, "/ugv/controller", "ugv.ControllerStatus", controllerStatus()),
      spec(FoxgloveChannel::kS2cLink, "/ugv/link/s2c", "ugv.LinkStatus", linkStatus()),
      spec(FoxgloveChannel::kC2aLink, "/ugv/link/c2a", "ugv.LinkStatus", linkStatus()),
      spec(FoxgloveChannel::kActuator, "/ugv/actuator", "ugv.ActuatorStatus", actuatorStatus()),
  };
  return channels;
}

}  // namespace ugv
