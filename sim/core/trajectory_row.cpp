#include "sim/core/trajectory_row.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <sstream>

namespace ugv {

namespace {

const char* const kColumns[] = {
    "slot", "t_s", "x", "y", "theta", "ref_x", "ref_y", "ref_theta", "est_x", "est_y", "est_theta",
    "v", "omega", "meas_slot", "meas_range", "meas_bearing", "aoi_sc", "aoi_ca", "s2c_dropped",
    "s2c_delay", "c2a_dropped", "c2a_delay", "controller_status", "controller_status_name",
    "controller_iterations", "controller_fallback", "controller_route", "buffer_exhausted"};
constexpr std::size_t kColumnCount = sizeof(kColumns) / sizeof(kColumns[0]);

std::string optionalSlot(const std::optional<Slot>& s) { return s ? std::to_string(*s) : ""; }

}  // namespace

std::string trajectoryCsvHeader() {
  std::string header;
  for (const char* c : kColumns) header += (header.empty() ? "" : ",") + std::string(c);
  return header;
}

std::string toCsvLine(const TrajectoryRow& r) {
  // Optional fields are empty when absent.
  const std::string meas_slot = r.measurement ? std::to_string(r.measurement->generation_slot) : "";
  const std::string meas_range = r.measurement ? fmt::format("{}", r.measurement->measurement.range) : "";
  const std::string meas_bearing = r.measurement ? fmt::format("{}", r.measurement->measurement.bearing) : "";
  return fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                     r.slot, r.time_s, r.truth.x, r.truth.y, r.truth.theta, r.reference.x, r.reference.y,
                     r.reference.theta, r.estimate.x, r.estimate.y, r.estimate.theta, r.applied.v,
                     r.applied.omega, meas_slot, meas_range, meas_bearing, optionalSlot(r.sensor_age),
                     optionalSlot(r.control_age), r.s2c_dropped ? 1 : 0, r.s2c_delay,
                     r.c2a_dropped ? 1 : 0, r.c2a_delay, r.controller_status, r.controller_status_name,
                     r.controller_iterations, r.controller_fallback ? 1 : 0, r.controller_route,
                     r.buffer_exhausted ? 1 : 0);
}

std::optional<TrajectoryRow> parseCsvLine(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream stream(line);
  for (std::string field; std::getline(stream, field, ',');) f.push_back(field);
  if (!line.empty() && line.back() == ',') f.emplace_back();
  if (f.size() != kColumnCount) return std::nullopt;
  try {
    TrajectoryRow r;
    r.slot = std::stoll(f[0]);
    auto d = [&](int i) { return std::stod(f[i]); };
    r.time_s = d(1);
    auto opt_slot = [&](int i) { return f[i].empty() ? std::optional<Slot>() : std::optional<Slot>(std::stoll(f[i])); };
    r.truth = {d(2), d(3), d(4)};
    r.reference = {d(5), d(6), d(7)};
    r.estimate = {d(8), d(9), d(10)};
    r.applied = {d(11), d(12)};
    if (!f[13].empty()) {
      SensorReading m;
      m.generation_slot = std::stoll(f[13]);
      m.measurement = {d(14), d(15)};
      r.measurement = m;
    }
    r.sensor_age = opt_slot(16);
    r.control_age = opt_slot(17);
    r.s2c_dropped = f[18] == "1";
    r.s2c_delay = std::stoi(f[19]);
    r.c2a_dropped = f[20] == "1";
    r.c2a_delay = std::stoi(f[21]);
    r.controller_status = std::stoi(f[22]);
    r.controller_status_name = f[23];
    r.controller_iterations = std::stoi(f[24]);
    r.controller_fallback = f[25] == "1";
    r.controller_route = std::stoi(f[26]);
    r.buffer_exhausted = f[27] == "1";
    return r;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace ugv
