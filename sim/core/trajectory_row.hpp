// One row of trajectory.csv: everything that happened in one slot, as the
// four roles' records of it (common/slot_record.hpp) side by side.
//
// The same rows are built by ugv_sim and by the merge of a distributed run's
// parts, and the metrics are computed from these rows alone, so both paths
// report identical numbers for identical runs. Every trajectory.csv column is
// a pure function of (config, seed): wall-clock figures (the controller's
// compute time) go to timing.csv instead, so trajectory.csv is identical,
// byte for byte, between runs.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/slot_record.hpp"
#include "common/types.hpp"

namespace ugv {

struct TrajectoryRow {
  SensorRecord sensor;
  ControllerRecord controller;
  LinkRecord s2c;  ///< the S->C link: fate of the sensor packet sent at k
  LinkRecord c2a;  ///< the C->A link: fate of the control packet sent at k
  ActuatorRecord actuator;

  /// Calls f(column_prefix, record) for each record, in this order; a field
  /// `name` of a record is the trajectory.csv column prefix + name, if that
  /// is one of trajectoryColumns() (the first record to name it fills it).
  template <typename Self, typename F>
  static void records(Self& row, F&& f) {
    f("", row.sensor);
    f("", row.controller);
    f("s2c_", row.s2c);
    f("c2a_", row.c2a);
    f("", row.actuator);
  }

  Slot slot() const { return sensor.slot; }
  /// The reading the controller accepted at k (no obstacles: see
  /// obstacles.csv), if any.
  std::optional<SensorReading> measurement() const;
};

/// The columns of trajectory.csv, in file order.
const std::vector<std::string>& trajectoryColumns();
/// The CSV header line (no newline).
std::string trajectoryCsvHeader();
/// One CSV line (no newline); values as common/csv_value.hpp writes them.
std::string toCsvLine(const TrajectoryRow& row);
/// Parses a line written by toCsvLine; empty optional on a malformed line.
/// Fields that are not trajectory.csv columns keep their defaults.
std::optional<TrajectoryRow> parseCsvLine(const std::string& line);

}  // namespace ugv
