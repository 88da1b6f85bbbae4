#include "common/dds/telemetry_converters.hpp"

#include <optional>
#include <stdexcept>
#include <string>

#include "common/dds/converters.hpp"

namespace ugv {
namespace {

// The converters of converters.hpp, beside this file's own below.
using ::ugv::fromMsg;
using ::ugv::toMsg;

void checkSlot(const ugv_msgs::PacketHeader& header, Slot slot, const char* what) {
  if (header.generation_slot() != slot) {
    throw std::invalid_argument(std::string(what) + ": header slot " + std::to_string(header.generation_slot()) +
                                " differs from the record's slot " + std::to_string(slot));
  }
}

ugv_msgs::TelemetryPose toMsg(const Pose& p) {
  ugv_msgs::TelemetryPose msg;
  msg.x(p.x);
  msg.y(p.y);
  msg.theta(p.theta);
  return msg;
}
Pose fromMsg(const ugv_msgs::TelemetryPose& msg) { return Pose{msg.x(), msg.y(), msg.theta()}; }

// A deadline count on the wire: -1 when there is none (lock-step keeps no
// deadlines), as an age's -1 is no packet yet; never a 0 that was not counted.
long long countToMsg(const std::optional<long>& count) { return count.value_or(-1); }
std::optional<long> countFromMsg(long long count) {
  return count >= 0 ? std::optional<long>(static_cast<long>(count)) : std::nullopt;
}

template <typename Msg, typename T>
void putAll(std::vector<Msg>& out, const std::vector<T>& in, std::uint32_t bound, const char* what) {
  checkBound(in.size(), bound, what);
  out.clear();
  for (const T& value : in) out.push_back(toMsg(value));
}
template <typename T, typename Msg>
std::vector<T> takeAll(const std::vector<Msg>& in) {
  std::vector<T> out;
  out.reserve(in.size());
  for (const Msg& msg : in) out.push_back(fromMsg(msg));
  return out;
}

}  // namespace

ugv_msgs::PlantTelemetry toMsg(const PlantTelemetry& t, const ugv_msgs::PacketHeader& header, double ts_s) {
  checkSlot(header, t.record.slot, "PlantTelemetry");
  ugv_msgs::PlantTelemetry msg;
  msg.header(header);
  msg.ts_s(ts_s);
  msg.t_s(t.record.time_s);
  msg.truth(toMsg(t.record.truth));
  msg.reference(toMsg(t.record.reference));
  msg.applied(toMsg(t.record.applied));
  msg.input_missing(t.record.input_missing);
  putAll(msg.obstacles(), t.obstacles, ugv_msgs::MAX_OBSTACLES, "PlantTelemetry.obstacles");
  msg.deadline_misses(countToMsg(t.deadline_misses));
  return msg;
}

PlantTelemetry fromMsg(const ugv_msgs::PlantTelemetry& msg) {
  PlantTelemetry t;
  t.record.slot = msg.header().generation_slot();
  t.record.time_s = msg.t_s();
  t.record.truth = fromMsg(msg.truth());
  t.record.reference = fromMsg(msg.reference());
  t.record.applied = fromMsg(msg.applied());
  t.record.input_missing = msg.input_missing();
  t.obstacles = takeAll<Obstacle>(msg.obstacles());
  t.deadline_misses = countFromMsg(msg.deadline_misses());
  return t;
}

ugv_msgs::ControllerTelemetry toMsg(const ControllerTelemetry& t, const ugv_msgs::PacketHeader& header, double ts_s) {
  checkSlot(header, t.record.slot, "ControllerTelemetry");
  ugv_msgs::ControllerTelemetry msg;
  msg.header(header);
  msg.ts_s(ts_s);
  msg.estimate(toMsg(t.record.estimate));
  msg.has_covariance(t.covariance.has_value());
  if (t.covariance) msg.covariance(*t.covariance);
  putAll(msg.planned(), t.planned, ugv_msgs::MAX_TELEMETRY_NODES, "ControllerTelemetry.planned");
  putAll(msg.kept_clear(), t.kept_clear, ugv_msgs::MAX_OBSTACLES, "ControllerTelemetry.kept_clear");
  msg.safety_radius(t.safety_radius);
  putAll(msg.path_window(), t.path_window, ugv_msgs::MAX_INPUTS, "ControllerTelemetry.path_window");
  msg.aoi_s2c(t.record.sensor_age.value_or(-1));
  msg.readings_delivered(t.record.readings_delivered);
  msg.status(t.record.status);
  if (t.record.status_name.size() > 64) throw std::length_error("ControllerTelemetry.status_name exceeds 64 characters");
  msg.status_name(t.record.status_name);
  msg.iterations(t.record.iterations);
  msg.fallback(t.record.fallback);
  msg.route(t.record.route);
  msg.compute_ms(t.record.compute_ms);
  msg.deadline_misses(countToMsg(t.deadline_misses));
  return msg;
}

ControllerTelemetry fromMsg(const ugv_msgs::ControllerTelemetry& msg) {
  ControllerTelemetry t;
  t.record.slot = msg.header().generation_slot();
  t.record.estimate = fromMsg(msg.estimate());
  if (msg.has_covariance()) t.covariance = msg.covariance();
  t.planned = takeAll<Pose>(msg.planned());
  t.kept_clear = takeAll<Obstacle>(msg.kept_clear());
  t.safety_radius = msg.safety_radius();
  t.path_window = takeAll<Pose>(msg.path_window());
  if (msg.aoi_s2c() >= 0) t.record.sensor_age = msg.aoi_s2c();
  t.record.readings_delivered = msg.readings_delivered();
  t.record.status = msg.status();
  t.record.status_name = msg.status_name().to_string();
  t.record.iterations = msg.iterations();
  t.record.fallback = msg.fallback();
  t.record.route = msg.route();
  t.record.compute_ms = msg.compute_ms();
  t.deadline_misses = countFromMsg(msg.deadline_misses());
  return t;
}

ugv_msgs::LinkTelemetry toMsg(const LinkTelemetry& t, const ugv_msgs::PacketHeader& header, double ts_s) {
  checkSlot(header, t.record.slot, "LinkTelemetry");
  ugv_msgs::LinkTelemetry msg;
  msg.header(header);
  msg.ts_s(ts_s);
  msg.sensor_to_controller(t.sensor_to_controller);
  msg.dropped(t.record.dropped);
  msg.delay(t.record.delay);
  msg.delivered(t.record.delivered);
  msg.rejected(t.record.rejected);
  msg.deadline_misses(countToMsg(t.deadline_misses));
  return msg;
}

LinkTelemetry fromMsg(const ugv_msgs::LinkTelemetry& msg) {
  return LinkTelemetry{msg.sensor_to_controller(),
                       LinkRecord{msg.header().generation_slot(), msg.dropped(), msg.delay(), msg.delivered(),
                                  msg.rejected()},
                       countFromMsg(msg.deadline_misses())};
}

ugv_msgs::ActuatorTelemetry toMsg(const ActuatorTelemetry& t, const ugv_msgs::PacketHeader& header, double ts_s) {
  checkSlot(header, t.record.slot, "ActuatorTelemetry");
  ugv_msgs::ActuatorTelemetry msg;
  msg.header(header);
  msg.ts_s(ts_s);
  msg.applied(toMsg(t.record.applied));
  msg.aoi_c2a(t.record.control_age.value_or(-1));
  msg.buffer_exhausted(t.record.buffer_exhausted);
  msg.sequences_delivered(t.record.sequences_delivered);
  msg.deadline_misses(countToMsg(t.deadline_misses));
  return msg;
}

ActuatorTelemetry fromMsg(const ugv_msgs::ActuatorTelemetry& msg) {
  ActuatorTelemetry t;
  t.record.slot = msg.header().generation_slot();
  t.record.applied = fromMsg(msg.applied());
  if (msg.aoi_c2a() >= 0) t.record.control_age = msg.aoi_c2a();
  t.record.buffer_exhausted = msg.buffer_exhausted();
  t.record.sequences_delivered = msg.sequences_delivered();
  t.deadline_misses = countFromMsg(msg.deadline_misses());
  return t;
}

}  // namespace ugv
