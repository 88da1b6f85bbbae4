// The per-slot parts of a distributed run (see csv_part.hpp), one per
// process duty, and what each contributes to a trajectory.csv row:
//
//   sensor.csv        truth and reference at the start of slot k
//   controller.csv    estimate, accepted measurement, S->C age, solver facts,
//                     compute time (timing.csv)
//   channel_s2c.csv   fate of the sensor packet sent at k
//   channel_c2a.csv   fate of the control packet sent at k
//   actuator.csv      applied input, C->A age, buffer exhausted
//
// Every value is written exactly (see csv_part.hpp), so ugv_merge rebuilds
// rows identical to ugv_sim's.
#pragma once

#include <optional>
#include <string>

#include "common/types.hpp"

namespace ugv {

struct SensorPart {
  static constexpr const char* kFile = "sensor.csv";
  Slot slot = 0;
  double time_s = 0.0;
  Pose truth;
  Pose reference;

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
  }
};

struct ControllerPart {
  static constexpr const char* kFile = "controller.csv";
  Slot slot = 0;
  Pose estimate;
  std::optional<Slot> meas_slot;  ///< the reading accepted at k, if any
  std::optional<double> meas_range;
  std::optional<double> meas_bearing;
  std::optional<Slot> sensor_age;
  int readings_delivered = 0;  ///< readings in the S->C frame of slot k
  int status = 0;
  std::string status_name;
  int iterations = 0;
  bool fallback = false;
  int route = 0;
  double compute_ms = 0.0;  ///< wall clock; informational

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
    f("compute_ms", p.compute_ms);
  }
};

/// One emulated link; the file name is the link's.
template <const char* File>
struct LinkPart {
  static constexpr const char* kFile = File;
  Slot slot = 0;
  bool dropped = false;  ///< fate of the packet sent at k
  int delay_slots = 0;
  int delivered = 0;  ///< packets delivered at k (the frame's size)
  bool rejected = false;  ///< the packet of slot k failed validation; not sent

  template <typename Self, typename F>
  static void fields(Self& p, F&& f) {
    f("slot", p.slot);
    f("dropped", p.dropped);
    f("delay_slots", p.delay_slots);
    f("delivered", p.delivered);
    f("rejected", p.rejected);
  }
};

inline constexpr char kS2cPartFile[] = "channel_s2c.csv";
inline constexpr char kC2aPartFile[] = "channel_c2a.csv";
using S2cPart = LinkPart<kS2cPartFile>;
using C2aPart = LinkPart<kC2aPartFile>;

struct ActuatorPart {
  static constexpr const char* kFile = "actuator.csv";
  Slot slot = 0;
  Input applied;
  std::optional<Slot> control_age;
  bool buffer_exhausted = false;
  int sequences_delivered = 0;  ///< sequences in the C->A frame of slot k

  template <typename Self, typename F>
  static void fields(Self& p, F&& f) {
    f("slot", p.slot);
    f("v", p.applied.v);
    f("omega", p.applied.omega);
    f("aoi_ca", p.control_age);
    f("buffer_exhausted", p.buffer_exhausted);
    f("sequences_delivered", p.sequences_delivered);
  }
};

}  // namespace ugv
