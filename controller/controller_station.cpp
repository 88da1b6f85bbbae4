#include "controller/controller_station.hpp"

#include <chrono>

#include "common/validity.hpp"

namespace ugv {

ControllerStation::ControllerStation(std::unique_ptr<Controller> controller)
    : controller_(std::move(controller)) {}

StationDecision ControllerStation::onSlot(Slot k, std::vector<SensorReading> delivered) {
  bool fresher = false;
  for (SensorReading& reading : delivered) {
    if (!isValidReading(reading)) {
      ++invalid_readings_;
      continue;
    }
    fresher |= receiver_.offer(std::move(reading), k) == ReceiveStatus::kAccepted;
  }
  StationDecision out;
  out.accepted = fresher ? receiver_.freshest() : nullptr;
  out.sensor_age = receiver_.ageOfInformation(k);
  const auto start = std::chrono::steady_clock::now();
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
  r.compute_ms = station.compute_ms;
  return r;
}

}  // namespace ugv
