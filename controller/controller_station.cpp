#include "controller/controller_station.hpp"

#include <algorithm>
#include <chrono>
#include <optional>

#include "common/validity.hpp"

namespace ugv {

ControllerStation::ControllerStation(std::unique_ptr<Controller> controller)
    : controller_(std::move(controller)) {}

StationDecision ControllerStation::onSlot(Slot k, std::vector<SensorReading> delivered, const Deadline& deadline) {
  // Passed over: stale on arrival, or accepted and then superseded by a
  // fresher one of the same slot's delivery.
  std::vector<SensorReading> passed_over;
  std::optional<SensorReading> accepted_now;
  for (SensorReading& reading : delivered) {
    if (!isValidReading(reading)) {
      ++invalid_readings_;
      continue;
    }
    switch (receiver_.offer(reading, k)) {
      case ReceiveStatus::kAccepted:
        if (accepted_now) passed_over.push_back(std::move(*accepted_now));
        accepted_now = std::move(reading);
        break;
      case ReceiveStatus::kStale:
        passed_over.push_back(std::move(reading));
        break;
      default:
        break;
    }
  }
  std::sort(passed_over.begin(), passed_over.end(),
            [](const SensorReading& a, const SensorReading& b) { return a.generation_slot < b.generation_slot; });
  StationDecision out;
  out.accepted = accepted_now ? receiver_.freshest() : nullptr;
  out.sensor_age = receiver_.ageOfInformation(k);
  const auto start = std::chrono::steady_clock::now();
  controller_->observeOlder(k, passed_over);
  controller_->setSlotDeadline(deadline);
  out.decision = controller_->step(k, out.accepted);
  out.compute_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

ControllerRecord controllerRecord(Slot k, const StationDecision& station, int readings_delivered) {
  ControllerRecord r;
  r.slot = k;
  r.estimate = station.decision.estimate;
  if (station.accepted != nullptr) {
    r.meas_slot = station.accepted->generation_slot;
    r.meas_range = station.accepted->measurement.range;
    r.meas_bearing = station.accepted->measurement.bearing;
  }
  r.sensor_age = station.sensor_age;
  r.readings_delivered = readings_delivered;
  r.status = station.decision.status_code;
  r.status_name = station.decision.status;
  r.iterations = station.decision.iterations;
  r.fallback = station.decision.fallback;
  r.route = station.decision.route;
  r.guide = station.decision.guide;
  r.guide_ms = station.decision.guide_ms;
  r.guide_wait_ms = station.decision.guide_wait_ms;
  r.compute_ms = station.compute_ms;
  return r;
}

ControllerTelemetry controllerTelemetry(const ControllerRecord& record, const ControlDecision& decision,
                                        double safety_radius) {
  ControllerTelemetry t;
  t.record = record;
  t.covariance = decision.covariance;
  t.planned = decision.predicted_path;
  t.kept_clear = decision.kept_clear;
  t.safety_radius = safety_radius;
  t.path_window = decision.path_window;
  return t;
}

}  // namespace ugv
