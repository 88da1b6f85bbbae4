// The controller end of the loop as both ugv_sim and the ugv_controller
// process run it: the S->C smart receiver in front of a Controller, and the
// processing-time measurement around the controller's compute (the same for
// every method, so their times compare).
//
// Wall-clock time is measured but never fed back into a decision, so runs stay
// deterministic. Owns the controller; movable, not copyable.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "common/slot_record.hpp"
#include "common/smart_receiver.hpp"
#include "common/telemetry.hpp"
#include "controller/controller.hpp"

namespace ugv {

struct StationDecision {
  ControlDecision decision;
  double compute_ms = 0.0;           ///< wall time of Controller::step
  const SensorReading* accepted = nullptr;  ///< reading accepted this slot, if any
  std::optional<Slot> sensor_age;    ///< AoI of the freshest reading at this slot
};

/// The controller's record of slot k (`readings_delivered`: readings in the
/// S->C frame of slot k, before validation).
ControllerRecord controllerRecord(Slot k, const StationDecision& station, int readings_delivered);
/// What viewers are shown of the controller's slot: `record` and what
/// `decision` holds beyond it (covariance, planned nodes, kept-clear discs,
/// path window); `safety_radius` is kept from each disc's edge.
ControllerTelemetry controllerTelemetry(const ControllerRecord& record, const ControlDecision& decision,
                                        double safety_radius);

class ControllerStation {
 public:
  explicit ControllerStation(std::unique_ptr<Controller> controller);

  /// Slot k: offers every valid reading delivered at k to the smart receiver,
  /// hands the controller those it passed over (Controller::observeOlder),
  /// then runs it with the freshest one if it is new. Invalid readings are
  /// counted and never applied. `deadline` (real time): when the controller
  /// must have decided (Controller::setSlotDeadline); none in lock-step.
  StationDecision onSlot(Slot k, std::vector<SensorReading> delivered, const Deadline& deadline = Deadline());

  const SmartReceiver<SensorReading>& receiver() const { return receiver_; }
  const Controller& controller() const { return *controller_; }
  /// Readings rejected for non-finite or out-of-range content.
  long invalidReadings() const { return invalid_readings_; }

 private:
  std::unique_ptr<Controller> controller_;
  SmartReceiver<SensorReading> receiver_;
  long invalid_readings_ = 0;
};

}  // namespace ugv
