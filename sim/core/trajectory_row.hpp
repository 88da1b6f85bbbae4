// One row of trajectory.csv: everything that happened in one slot.
//
// The same schema is written by ugv_sim and by the merge of a distributed
// run's logs, and the metrics are computed from these rows alone, so both
// paths report identical numbers for identical runs. Every field is a pure
// function of (config, seed): wall-clock figures live in timing.csv instead,
// so trajectory.csv is identical, byte for byte, between runs.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/types.hpp"

namespace ugv {

struct TrajectoryRow {
  Slot slot = 0;
  double time_s = 0.0;  ///< slot * Ts
  Pose truth;        ///< s_k
  Pose reference;    ///< s_ref at k
  Pose estimate;     ///< the controller's estimate used at k
  Input applied;     ///< what the actuator applied at k (before disturbance)
  std::optional<SensorReading> measurement;  ///< accepted by the controller at k
  std::optional<Slot> sensor_age;    ///< AoI at the controller (S->C)
  std::optional<Slot> control_age;   ///< AoI at the actuator (C->A)
  bool s2c_dropped = false;  ///< fate of the sensor packet sent at k
  int s2c_delay = 0;
  bool c2a_dropped = false;  ///< fate of the control packet sent at k
  int c2a_delay = 0;
  int controller_status = 0;
  std::string controller_status_name;
  int controller_iterations = 0;
  bool controller_fallback = false;
  int controller_route = 0;  ///< as ControlDecision::route
  bool buffer_exhausted = false;
};

/// The CSV header line (no newline).
std::string trajectoryCsvHeader();
/// One CSV line (no newline). Doubles are written in shortest round-trip form.
std::string toCsvLine(const TrajectoryRow& row);
/// Parses a line written by toCsvLine; empty optional on a malformed line.
/// Obstacles are not part of the row (see obstacles.csv).
std::optional<TrajectoryRow> parseCsvLine(const std::string& line);

}  // namespace ugv
