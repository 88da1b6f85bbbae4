#include "controller/controller_station.hpp"

#include <chrono>
#include <cmath>

namespace ugv {

ControllerStation::ControllerStation(std::unique_ptr<Controller> controller)
    : controller_(std::move(controller)) {}

bool isValidReading(const SensorReading& reading) {
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(reading.measurement.range) || !finite(reading.measurement.bearing)) return false;
  for (const Obstacle& o : reading.obstacles) {
    if (!finite(o.x) || !finite(o.y) || !finite(o.heading) || !finite(o.speed) || !finite(o.radius) ||
        o.radius <= 0.0 || o.speed < 0.0) {
      return false;
    }
  }
  return true;
}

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

}  // namespace ugv
