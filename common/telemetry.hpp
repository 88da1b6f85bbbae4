// What a run shows of one slot beyond its control path, one struct per role:
// the role's record of the slot (common/slot_record.hpp) and the facts a
// viewer wants that no record holds (the true obstacles, the estimate's
// covariance, the planned nodes, the guidance in force, deadline misses).
//
// The same structs feed run.mcap (ugv_sim and ugv_merge fill them from the
// run's rows) and the telemetry topics of idl/ugv_telemetry.idl (the
// distributed processes publish them, common/dds/telemetry_converters.hpp;
// ugv_monitor --foxglove serves them), and foxglove/encode.hpp turns each
// into its channels' messages, so a recording and a live view carry the
// same messages for the same slot. Plain aggregates: copy freely.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "common/slot_record.hpp"
#include "common/types.hpp"

namespace ugv {

/// Slot k's start in nanoseconds of run time, k * round(Ts in ns): the log
/// time of every message of slot k, so plots line up with trajectory.csv's t_s.
std::int64_t slotTimeNs(Slot k, double ts_s);

struct PlantTelemetry {
  SensorRecord record;              ///< truth, reference, applied input of the slot
  std::vector<Obstacle> obstacles;  ///< the true obstacles at the slot's start
  /// The plant's deadline misses so far (real time); none where unknown
  /// (a merged run's slots), 0 in lock-step, which has no deadline.
  std::optional<long> deadline_misses;
};

struct ControllerTelemetry {
  ControllerRecord record;  ///< estimate, accepted reading, solver facts
  /// The estimate's covariance over (x, y, theta), row-major, if the
  /// controller keeps one (the MPC's EKF).
  std::optional<std::array<double, 9>> covariance;
  std::vector<Pose> planned;  ///< the predicted states of the plan (MPC nodes)
  /// The obstacles as the plan kept clear of them: predicted to the slot,
  /// each radius grown by the estimate's uncertainty margin.
  std::vector<Obstacle> kept_clear;
  double safety_radius = 0.0;    ///< kept from each kept_clear disc's edge, metres
  std::vector<Pose> path_window;  ///< the path guide's path from the slot on, if one is in force
  std::optional<long> deadline_misses;  ///< as PlantTelemetry's, the controller's
};

/// One emulated link ("s2c" or "c2a").
struct LinkTelemetry {
  bool sensor_to_controller = true;  ///< S->C, else C->A
  LinkRecord record;
  std::optional<long> deadline_misses;  ///< the channel process's
};

struct ActuatorTelemetry {
  ActuatorRecord record;
  std::optional<long> deadline_misses;  ///< the actuator's
};

}  // namespace ugv
