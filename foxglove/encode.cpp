#include "foxglove/encode.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <utility>

namespace ugv {

std::int64_t slotTimeNs(Slot k, double ts_s) { return k * std::llround(ts_s * 1e9); }

namespace {

using nlohmann::json;

constexpr std::int64_t kNsPerS = 1'000'000'000;

json timeOf(std::int64_t ns) { return {{"sec", ns / kNsPerS}, {"nsec", ns % kNsPerS}}; }
json vec3(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }
json yaw(double theta) {
  return {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(theta / 2.0)}, {"w", std::cos(theta / 2.0)}};
}
json poseJson(double x, double y, double z, double theta) {
  return {{"position", vec3(x, y, z)}, {"orientation", yaw(theta)}};
}
json rgba(double r, double g, double b, double a) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }
template <typename T>
json orNull(const std::optional<T>& value) {
  return value ? json(*value) : json(nullptr);
}

/// A scene entity in the world frame with no primitive yet (lifetime 0: it
/// stays until the next update of its id replaces it).
json entity(std::int64_t ns, std::string id) {
  return {{"timestamp", timeOf(ns)},    {"frame_id", kWorldFrame},   {"id", std::move(id)},
          {"lifetime", timeOf(0)},      {"frame_locked", false},     {"metadata", json::array()},
          {"arrows", json::array()},    {"cubes", json::array()},    {"spheres", json::array()},
          {"cylinders", json::array()}, {"lines", json::array()},    {"triangles", json::array()},
          {"texts", json::array()},     {"models", json::array()}};
}

json arrow(const Pose& p, const json& color) {
  return {{"pose", poseJson(p.x, p.y, 0.05, p.theta)}, {"shaft_length", 0.25}, {"shaft_diameter", 0.04},
          {"head_length", 0.1}, {"head_diameter", 0.1}, {"color", color}};
}
json disc(double x, double y, double radius, double height, const json& color) {
  return {{"pose", poseJson(x, y, height / 2.0, 0.0)}, {"size", vec3(2.0 * radius, 2.0 * radius, height)},
          {"bottom_scale", 1.0}, {"top_scale", 1.0}, {"color", color}};
}
json sphere(double x, double y, double diameter, const json& color) {
  return {{"pose", poseJson(x, y, 0.05, 0.0)}, {"size", vec3(diameter, diameter, diameter)}, {"color", color}};
}
/// A line strip through `path` (foxglove.LinePrimitive type 0).
json lineStrip(const std::vector<Pose>& path, double thickness, const json& color) {
  json points = json::array();
  for (const Pose& p : path) points.push_back(vec3(p.x, p.y, 0.03));
  return {{"type", 0}, {"pose", poseJson(0.0, 0.0, 0.0, 0.0)}, {"thickness", thickness}, {"scale_invariant", false},
          {"points", std::move(points)}, {"color", color}, {"colors", json::array()}, {"indices", json::array()}};
}

json poseInFrame(std::int64_t ns, const Pose& p) {
  return {{"timestamp", timeOf(ns)}, {"frame_id", kWorldFrame}, {"pose", poseJson(p.x, p.y, 0.0, p.theta)}};
}
json transform(std::int64_t ns, const char* child, const Pose& p) {
  return {{"timestamp", timeOf(ns)}, {"parent_frame_id", kWorldFrame}, {"child_frame_id", child},
          {"translation", vec3(p.x, p.y, 0.0)}, {"rotation", yaw(p.theta)}};
}
json sceneUpdate(json entities) { return {{"deletions", json::array()}, {"entities", std::move(entities)}}; }

void emit(std::vector<FoxgloveMessage>& out, FoxgloveChannel channel, std::int64_t ns, const json& message) {
  out.push_back(FoxgloveMessage{channel, ns, message.dump()});
}

}  // namespace

void encodeTelemetry(const PlantTelemetry& plant, double ts_s, std::vector<FoxgloveMessage>& out) {
  const SensorRecord& r = plant.record;
  const std::int64_t ns = slotTimeNs(r.slot, ts_s);
  emit(out, FoxgloveChannel::kTruePose, ns, poseInFrame(ns, r.truth));
  emit(out, FoxgloveChannel::kTransforms, ns, transform(ns, kVehicleFrame, r.truth));

  json entities = json::array();
  for (const Obstacle& o : plant.obstacles) {
    json e = entity(ns, "obstacle/" + std::to_string(o.id));
    e["metadata"] = json::array({{{"key", "id"}, {"value", std::to_string(o.id)}}});
    e["cylinders"].push_back(disc(o.x, o.y, o.radius, 0.3, rgba(0.8, 0.2, 0.2, 0.9)));
    entities.push_back(std::move(e));
  }
  json reference = entity(ns, "reference");
  reference["spheres"].push_back(sphere(r.reference.x, r.reference.y, 0.08, rgba(0.1, 0.7, 0.2, 1.0)));
  entities.push_back(std::move(reference));
  json vehicle = entity(ns, "vehicle");
  vehicle["arrows"].push_back(arrow(r.truth, rgba(0.1, 0.3, 0.9, 1.0)));
  entities.push_back(std::move(vehicle));
  emit(out, FoxgloveChannel::kScene, ns, sceneUpdate(std::move(entities)));

  emit(out, FoxgloveChannel::kPlant, ns,
       {{"slot", r.slot},
        {"t_s", r.time_s},
        {"x", r.truth.x},
        {"y", r.truth.y},
        {"theta", r.truth.theta},
        {"ref_x", r.reference.x},
        {"ref_y", r.reference.y},
        {"ref_theta", r.reference.theta},
        {"position_error_m", std::hypot(r.truth.x - r.reference.x, r.truth.y - r.reference.y)},
        {"v", r.applied.v},
        {"omega", r.applied.omega},
        {"input_missing", r.input_missing},
        {"deadline_misses", orNull(plant.deadline_misses)}});
}

void encodeTelemetry(const ControllerTelemetry& controller, double ts_s, std::vector<FoxgloveMessage>& out) {
  const ControllerRecord& r = controller.record;
  const std::int64_t ns = slotTimeNs(r.slot, ts_s);
  emit(out, FoxgloveChannel::kEstimatedPose, ns, poseInFrame(ns, r.estimate));
  emit(out, FoxgloveChannel::kTransforms, ns, transform(ns, kEstimateFrame, r.estimate));

  json discs = entity(ns, "safety_discs");
  for (const Obstacle& o : controller.kept_clear) {
    discs["cylinders"].push_back(disc(o.x, o.y, o.radius + controller.safety_radius, 0.02, rgba(1.0, 0.6, 0.0, 0.25)));
  }
  json estimate = entity(ns, "estimate");
  estimate["arrows"].push_back(arrow(r.estimate, rgba(1.0, 0.5, 0.0, 1.0)));
  json planned = entity(ns, "planned_nodes");
  planned["lines"].push_back(lineStrip(controller.planned, 0.02, rgba(0.0, 0.8, 0.9, 1.0)));
  for (const Pose& p : controller.planned) planned["spheres"].push_back(sphere(p.x, p.y, 0.04, rgba(0.0, 0.8, 0.9, 1.0)));
  json window = entity(ns, "path_window");
  window["lines"].push_back(lineStrip(controller.path_window, 0.03, rgba(0.6, 0.2, 0.8, 0.8)));
  emit(out, FoxgloveChannel::kScene, ns,
       sceneUpdate(json::array({std::move(discs), std::move(estimate), std::move(planned), std::move(window)})));

  json covariance = nullptr, std_x = nullptr, std_y = nullptr, std_theta = nullptr;
  if (controller.covariance) {
    const std::array<double, 9>& p = *controller.covariance;
    covariance = p;
    std_x = std::sqrt(p[0]);
    std_y = std::sqrt(p[4]);
    std_theta = std::sqrt(p[8]);
  }
  emit(out, FoxgloveChannel::kController, ns,
       {{"slot", r.slot},
        {"est_x", r.estimate.x},
        {"est_y", r.estimate.y},
        {"est_theta", r.estimate.theta},
        {"covariance", covariance},
        {"std_x_m", std_x},
        {"std_y_m", std_y},
        {"std_theta_rad", std_theta},
        {"aoi_s2c_slots", orNull(r.sensor_age)},
        {"readings_delivered", r.readings_delivered},
        {"solve_ms", r.compute_ms},
        {"iterations", r.iterations},
        {"status", r.status},
        {"status_name", r.status_name},
        {"fallback", r.fallback},
        {"route", r.route},
        {"planned_nodes", controller.planned.size()},
        {"path_window_slots", controller.path_window.size()},
        {"deadline_misses", orNull(controller.deadline_misses)}});
}

void encodeTelemetry(const LinkTelemetry& link, double ts_s, std::vector<FoxgloveMessage>& out) {
  const LinkRecord& r = link.record;
  const std::int64_t ns = slotTimeNs(r.slot, ts_s);
  // A lost (or refused) packet has no delay.
  const bool lost = r.dropped || r.rejected;
  emit(out, link.sensor_to_controller ? FoxgloveChannel::kS2cLink : FoxgloveChannel::kC2aLink, ns,
       {{"slot", r.slot},
        {"lost", lost},
        {"delay_slots", lost ? json(nullptr) : json(r.delay)},
        {"delay_ms", lost ? json(nullptr) : json(r.delay * ts_s * 1e3)},
        {"delivered", r.delivered},
        {"rejected", r.rejected},
        {"deadline_misses", orNull(link.deadline_misses)}});
}

void encodeTelemetry(const ActuatorTelemetry& actuator, double ts_s, std::vector<FoxgloveMessage>& out) {
  const ActuatorRecord& r = actuator.record;
  const std::int64_t ns = slotTimeNs(r.slot, ts_s);
  emit(out, FoxgloveChannel::kActuator, ns,
       {{"slot", r.slot},
        {"v", r.applied.v},
        {"omega", r.applied.omega},
        {"aoi_c2a_slots", orNull(r.control_age)},
        {"buffer_exhausted", r.buffer_exhausted},
        {"sequences_delivered", r.sequences_delivered},
        {"deadline_misses", orNull(actuator.deadline_misses)}});
}

}  // namespace ugv
