#include "sim/core/trajectory_row.hpp"

#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "common/csv_value.hpp"

namespace ugv {

namespace {

/// Index of each trajectory.csv column.
const std::unordered_map<std::string, std::size_t>& columnIndex() {
  static const std::unordered_map<std::string, std::size_t> index = [] {
    std::unordered_map<std::string, std::size_t> map;
    for (std::size_t i = 0; i < trajectoryColumns().size(); ++i) map.emplace(trajectoryColumns()[i], i);
    return map;
  }();
  return index;
}

/// Calls f(column_index, member) for every record field that is a
/// trajectory.csv column, the first record naming a column only.
template <typename Row, typename F>
void forEachColumn(Row& row, F&& f) {
  std::vector<bool> seen(trajectoryColumns().size(), false);
  Row::records(row, [&](const char* prefix, auto& record) {
    std::decay_t<decltype(record)>::fields(record, [&](const char* name, auto& member) {
      const auto it = columnIndex().find(prefix + std::string(name));
      if (it == columnIndex().end() || seen[it->second]) return;
      seen[it->second] = true;
      f(it->second, member);
    });
  });
}

}  // namespace

std::optional<SensorReading> TrajectoryRow::measurement() const {
  if (!controller.meas_slot) return std::nullopt;
  SensorReading reading;
  reading.generation_slot = *controller.meas_slot;
  reading.measurement = {controller.meas_range.value_or(0.0), controller.meas_bearing.value_or(0.0)};
  return reading;
}

const std::vector<std::string>& trajectoryColumns() {
  static const std::vector<std::string> columns = {
      "slot", "t_s", "x", "y", "theta", "ref_x", "ref_y", "ref_theta", "est_x", "est_y", "est_theta",
      "v", "omega", "meas_slot", "meas_range", "meas_bearing", "aoi_sc", "aoi_ca", "s2c_dropped",
      "s2c_delay", "c2a_dropped", "c2a_delay", "controller_status", "controller_status_name",
      "controller_iterations", "controller_fallback", "controller_route", "controller_guide",
      "buffer_exhausted",
      "plant_input_missing"};
  return columns;
}

std::string trajectoryCsvHeader() {
  std::string header;
  for (const std::string& c : trajectoryColumns()) header += (header.empty() ? "" : ",") + c;
  return header;
}

std::string toCsvLine(const TrajectoryRow& row) {
  std::vector<std::string> values(trajectoryColumns().size());
  forEachColumn(row, [&](std::size_t i, const auto& member) { values[i] = csv::format(member); });
  std::string line;
  for (std::size_t i = 0; i < values.size(); ++i) line += (i == 0 ? "" : ",") + values[i];
  return line;
}

std::optional<TrajectoryRow> parseCsvLine(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream stream(line);
  for (std::string field; std::getline(stream, field, ',');) f.push_back(field);
  if (!line.empty() && line.back() == ',') f.emplace_back();
  if (f.size() != trajectoryColumns().size()) return std::nullopt;
  TrajectoryRow row;
  try {
    forEachColumn(row, [&](std::size_t i, auto& member) { csv::parse(f[i], member); });
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
  // Every record's slot is the row's.
  row.controller.slot = row.s2c.slot = row.c2a.slot = row.actuator.slot = row.sensor.slot;
  return row;
}

}  // namespace ugv
