// The per-slot record of a run, one struct per role: what that role knows
// about slot k. ugv_sim puts the four side by side in a TrajectoryRow; each
// distributed process writes its own as its part file (node/run_parts.hpp),
// and ugv_merge puts the parts side by side again, so both paths write the
// same trajectory.csv from the same structs.
//
// Each record has one field list, `fields(self, f)`, calling
// f(column_name, member) once per field, in order. That list alone defines
// the part file's columns, its writing and parsing, and which fields are
// trajectory.csv columns: a field is one when its name (for a link, after
// the prefix "s2c_" or "c2a_") is in trajectoryColumns()
// (sim/core/trajectory_row.hpp); the others (counts of what was delivered,
// compute time) stay in the part. A new column is one field here, its value
// where the role fills the record, and its name in trajectoryColumns().
#pragma once

#include <optional>
#include <string>

#include "common/types.hpp"

namespace ugv {

/// The plant in slot k: where it was at the start, and what it applied.
struct SensorRecord {
  Slot slot = 0;
  double time_s = 0.0;  ///< slot * Ts
  Pose truth;           ///< s_k
  Pose reference;       ///< s_ref at k
  /// What the plant applied during k (before disturbance): the actuator's
  /// input of k, or v = omega = 0 when none reached it. These, not the
  /// actuator's record, are trajectory.csv's v and omega.
  Input applied;
  /// No valid input of k reached the plant (in real time: by the end of k),
  /// so it stopped. Never in ugv_sim.
  bool input_missing = false;

  template <typename Self, typename F>
  static void fields(Self& p, F&& f) {
    f("slot", p.slot);
    f("t_s", p.time_s);
    f("x", p.truth.x);
    f("y", p.truth.y);
    f("theta", p.truth.theta);
    f("ref_x", p.reference.x);
    f("ref_y", p.reference.y);
    f("ref_theta", p.reference.theta);
    f("v", p.applied.v);
    f("omega", p.applied.omega);
    f("plant_input_missing", p.input_missing);
  }
};

/// The controller's slot k: its estimate, the reading it accepted, its solver.
struct ControllerRecord {
  Slot slot = 0;
  Pose estimate;                  ///< the estimate used at k
  std::optional<Slot> meas_slot;  ///< generation slot of the reading accepted at k, if any
  std::optional<double> meas_range;
  std::optional<double> meas_bearing;
  std::optional<Slot> sensor_age;  ///< AoI at the controller (S->C)
  int readings_delivered = 0;      ///< readings in the S->C frame of slot k
  int status = 0;
  std::string status_name;
  int iterations = 0;
  bool fallback = false;
  int route = 0;            ///< as ControlDecision::route
  int guide = 0;            ///< as ControlDecision::guide
  double compute_ms = 0.0;  ///< wall clock (timing.csv, never trajectory.csv)
  double guide_ms = 0.0;    ///< wall clock, as ControlDecision::guide_ms (timing.csv)
  double guide_wait_ms = 0.0;  ///< wall clock, as ControlDecision::guide_wait_ms (timing.csv)

  template <typename Self, typename F>
  static void fields(Self& p, F&& f) {
    f("slot", p.slot);
    f("est_x", p.estimate.x);
    f("est_y", p.estimate.y);
    f("est_theta", p.estimate.theta);
    f("meas_slot", p.meas_slot);
    f("meas_range", p.meas_range);
    f("meas_bearing", p.meas_bearing);
    f("aoi_sc", p.sensor_age);
    f("readings_delivered", p.readings_delivered);
    f("controller_status", p.status);
    f("controller_status_name", p.status_name);
    f("controller_iterations", p.iterations);
    f("controller_fallback", p.fallback);
    f("controller_route", p.route);
    f("controller_guide", p.guide);
    f("compute_ms", p.compute_ms);
    f("guide_ms", p.guide_ms);
    f("guide_wait_ms", p.guide_wait_ms);
  }
};

/// One emulated link at slot k.
struct LinkRecord {
  Slot slot = 0;
  bool dropped = false;  ///< fate of the packet sent at k
  int delay = 0;         ///< its delay in slots
  int delivered = 0;     ///< packets delivered at k (the frame's size)
  bool rejected = false;  ///< the packet of slot k failed validation; not sent

  template <typename Self, typename F>
  static void fields(Self& p, F&& f) {
    f("slot", p.slot);
    f("dropped", p.dropped);
    f("delay", p.delay);
    f("delivered", p.delivered);
    f("rejected", p.rejected);
  }
};

/// The actuator's slot k.
struct ActuatorRecord {
  Slot slot = 0;
  Input applied;                    ///< what the actuator applied at k and sent to the plant
  std::optional<Slot> control_age;  ///< AoI at the actuator (C->A)
  bool buffer_exhausted = false;
  int sequences_delivered = 0;  ///< sequences in the C->A frame of slot k

  template <typename Self, typename F>
  static void fields(Self& p, F&& f) {
    f("slot", p.slot);
    f("actuator_v", p.applied.v);
    f("actuator_omega", p.applied.omega);
    f("aoi_ca", p.control_age);
    f("buffer_exhausted", p.buffer_exhausted);
    f("sequences_delivered", p.sequences_delivered);
  }
};

}  // namespace ugv
