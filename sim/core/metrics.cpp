#include "sim/core/metrics.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "channel/link_emulator.hpp"
#include "common/angles.hpp"
#include "controller/mpc/guidance/path_guide.hpp"
#include "sensor/obstacle_field.hpp"

namespace ugv {

Percentiles percentiles(std::vector<double> values) {
  Percentiles p;
  if (values.empty()) return p;
  std::sort(values.begin(), values.end());
  const auto rank = [&](double q) {
    const auto index = static_cast<std::size_t>(std::ceil(q * values.size())) - 1;
    return values[std::min(index, values.size() - 1)];
  };
  p.median = rank(0.5);
  p.p95 = rank(0.95);
  p.p99 = rank(0.99);
  p.max = values.back();
  double sum = 0.0;
  for (double v : values) sum += v;
  p.mean = sum / values.size();
  return p;
}

namespace {

struct LinkTally {
  long packets = 0, dropped = 0, delay_sum = 0;
  LinkMetrics finish(const LinkOptions& link) const {
    LinkMetrics m;
    m.packets = packets;
    m.dropped = dropped;
    m.packet_error_rate = packets ? static_cast<double>(dropped) / packets : 0.0;
    m.mean_delay_slots = packets > dropped ? static_cast<double>(delay_sum) / (packets - dropped) : 0.0;
    m.analytical_packet_error_rate = analyticalPacketErrorRate(link);
    return m;
  }
};

}  // namespace

RunMetrics computeMetrics(const std::vector<TrajectoryRow>& rows, const ScenarioConfig& config,
                          const MetricsOptions& options) {
  RunMetrics m;
  m.slots = static_cast<long>(rows.size());
  if (rows.empty()) return m;
  const ObstacleField field(config.obstacles, config.ts_s);
  const Slot steady_from = rows.back().slot() - std::llround(options.steady_state_window_s / config.ts_s) + 1;

  double position_sum = 0, heading_sum = 0, increment_sum = 0, steady_position = 0, steady_heading = 0;
  double est_position_sq = 0, est_heading_sq = 0;
  long steady_count = 0;
  std::size_t settled_from = 0;  // first row of the final run of rows within the settling band
  std::vector<double> iterations, compute_ms, guide_ms;
  LinkTally s2c, c2a;
  m.min_clearance_m = std::numeric_limits<double>::infinity();

  for (std::size_t i = 0; i < rows.size(); ++i) {
    const TrajectoryRow& r = rows[i];
    const double position_error = std::hypot(r.sensor.truth.x - r.sensor.reference.x, r.sensor.truth.y - r.sensor.reference.y);
    const double heading_error = std::abs(radToDeg(wrapAngle(r.sensor.truth.theta - r.sensor.reference.theta)));
    position_sum += position_error;
    heading_sum += heading_error;
    if (position_error > options.settling_band_m) settled_from = i + 1;
    if (i > 0) {
      const TrajectoryRow& p = rows[i - 1];
      const double dtheta = wrapAngle(r.sensor.truth.theta - p.sensor.truth.theta);
      const double dtheta_ref = wrapAngle(r.sensor.reference.theta - p.sensor.reference.theta);
      increment_sum += std::abs(radToDeg(wrapAngle(dtheta - dtheta_ref)));
    }
    if (r.slot() >= steady_from) {
      steady_position += position_error;
      steady_heading += heading_error;
      ++steady_count;
    }
    est_position_sq += std::pow(r.controller.estimate.x - r.sensor.truth.x, 2) + std::pow(r.controller.estimate.y - r.sensor.truth.y, 2);
    est_heading_sq += std::pow(radToDeg(wrapAngle(r.controller.estimate.theta - r.sensor.truth.theta)), 2);

    double slot_clearance = std::numeric_limits<double>::infinity();
    for (const Obstacle& o : field.at(r.slot())) {
      slot_clearance = std::min(slot_clearance, std::hypot(r.sensor.truth.x - o.x, r.sensor.truth.y - o.y) -
                                                    config.robot.radius_m - o.radius);
    }
    m.min_clearance_m = std::min(m.min_clearance_m, slot_clearance);
    m.collisions += slot_clearance < 0.0 ? 1 : 0;

    iterations.push_back(r.controller.iterations);
    compute_ms.push_back(r.controller.compute_ms);
    m.solver_fallbacks += r.controller.fallback ? 1 : 0;
    m.route_slots += r.controller.route > 0 ? 1 : 0;
    m.route_replans += r.controller.route == 2 ? 1 : 0;
    const int guide = r.controller.guide;
    m.guide.asked += (guide & kGuideAsked) ? 1 : 0;
    m.guide.adopted += (guide & kGuideAdopted) ? 1 : 0;
    m.guide.adopted_late += (guide & kGuideAdopted) && (guide & kGuideLate) ? 1 : 0;
    m.guide.late += (guide & kGuideLate) ? 1 : 0;
    m.guide.dropped += (guide & kGuideDropped) ? 1 : 0;
    m.guide.infeasible += (guide & kGuideInfeasible) ? 1 : 0;
    if (r.controller.guide_ms > 0.0) guide_ms.push_back(r.controller.guide_ms);
    m.safe_stop_slots += r.actuator.buffer_exhausted ? 1 : 0;
    s2c.packets++;
    s2c.dropped += r.s2c.dropped;
    s2c.delay_sum += r.s2c.dropped ? 0 : r.s2c.delay;
    c2a.packets++;
    c2a.dropped += r.c2a.dropped;
    c2a.delay_sum += r.c2a.dropped ? 0 : r.c2a.delay;
  }
  const double n = static_cast<double>(rows.size());
  m.mean_position_error_m = position_sum / n;
  m.mean_heading_error_deg = heading_sum / n;
  m.mean_heading_increment_error_deg = rows.size() > 1 ? increment_sum / (n - 1) : 0.0;
  m.steady_state_position_error_m = steady_count ? steady_position / steady_count : 0.0;
  m.steady_state_heading_error_deg = steady_count ? steady_heading / steady_count : 0.0;
  m.settling_time_s = static_cast<double>(settled_from) * config.ts_s;
  m.position_rmse_m = std::sqrt(est_position_sq / n);
  m.heading_rmse_deg = std::sqrt(est_heading_sq / n);
  if (config.obstacles.empty()) m.min_clearance_m = 0.0;
  m.solve_ms = percentiles(compute_ms);
  m.iterations = percentiles(iterations);
  m.guide.planner_ms = percentiles(guide_ms);
  m.sensor_to_controller = s2c.finish(config.sensor_to_controller);
  m.controller_to_actuator = c2a.finish(config.controller_to_actuator);
  return m;
}

namespace {

void emitPercentiles(YAML::Emitter& out, const char* key, const Percentiles& p) {
  out << YAML::Key << key << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "median" << YAML::Value << p.median << YAML::Key << "mean" << YAML::Value << p.mean;
  out << YAML::Key << "p95" << YAML::Value << p.p95 << YAML::Key << "p99" << YAML::Value << p.p99;
  out << YAML::Key << "max" << YAML::Value << p.max << YAML::EndMap;
}

void emitLink(YAML::Emitter& out, const char* key, const LinkMetrics& l) {
  out << YAML::Key << key << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "packets" << YAML::Value << l.packets;
  out << YAML::Key << "dropped" << YAML::Value << l.dropped;
  out << YAML::Key << "packet_error_rate" << YAML::Value << l.packet_error_rate;
  out << YAML::Key << "analytical_packet_error_rate" << YAML::Value << l.analytical_packet_error_rate;
  out << YAML::Key << "mean_delay_slots" << YAML::Value << l.mean_delay_slots;
  if (l.network_dropped) out << YAML::Key << "network_dropped" << YAML::Value << *l.network_dropped;
  if (l.network_late_slots) out << YAML::Key << "network_late_slots" << YAML::Value << *l.network_late_slots;
  out << YAML::EndMap;
}

}  // namespace

std::string metricsYaml(const RunMetrics& m, const ScenarioConfig& config) {
  YAML::Emitter out;
  out.SetDoublePrecision(10);
  out << YAML::BeginMap;
  out << YAML::Key << "tracking" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "mean_position_error_m" << YAML::Value << m.mean_position_error_m;
  out << YAML::Key << "mean_heading_error_deg" << YAML::Value << m.mean_heading_error_deg;
  out << YAML::Key << "mean_heading_increment_error_deg" << YAML::Value << m.mean_heading_increment_error_deg;
  out << YAML::Key << "steady_state_position_error_m" << YAML::Value << m.steady_state_position_error_m;
  out << YAML::Key << "steady_state_heading_error_deg" << YAML::Value << m.steady_state_heading_error_deg;
  out << YAML::Key << "settling_time_s" << YAML::Value << m.settling_time_s;
  out << YAML::EndMap;
  out << YAML::Key << "safety" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "min_clearance_m" << YAML::Value << m.min_clearance_m;
  out << YAML::Key << "collisions" << YAML::Value << m.collisions;
  out << YAML::EndMap;
  out << YAML::Key << "estimation" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "position_rmse_m" << YAML::Value << m.position_rmse_m;
  out << YAML::Key << "heading_rmse_deg" << YAML::Value << m.heading_rmse_deg;
  out << YAML::EndMap;
  out << YAML::Key << "controller" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "algorithm" << YAML::Value << toString(config.controller.algorithm);
  // Only the paper's scheme runs the compensating estimator; the baselines
  // carry their own (documented) handling of stale data.
  if (config.controller.algorithm == ControllerAlgorithm::kMpc) {
    out << YAML::Key << "compensation" << YAML::Value
        << std::string(toString(config.controller.estimator.compensation));
  }
  emitPercentiles(out, "solve_ms", m.solve_ms);
  emitPercentiles(out, "iterations", m.iterations);
  out << YAML::Key << "solver_fallbacks" << YAML::Value << m.solver_fallbacks;
  out << YAML::Key << "route_slots" << YAML::Value << m.route_slots;
  out << YAML::Key << "route_replans" << YAML::Value << m.route_replans;
  out << YAML::Key << "path_guide" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "windows_asked" << YAML::Value << m.guide.asked;
  out << YAML::Key << "windows_adopted" << YAML::Value << m.guide.adopted;
  out << YAML::Key << "windows_adopted_late" << YAML::Value << m.guide.adopted_late;
  out << YAML::Key << "looks_late" << YAML::Value << m.guide.late;
  out << YAML::Key << "windows_dropped" << YAML::Value << m.guide.dropped;
  out << YAML::Key << "windows_infeasible" << YAML::Value << m.guide.infeasible;
  emitPercentiles(out, "planner_ms", m.guide.planner_ms);
  out << YAML::EndMap;
  out << YAML::EndMap;
  out << YAML::Key << "channel" << YAML::Value << YAML::BeginMap;
  emitLink(out, "sensor_to_controller", m.sensor_to_controller);
  emitLink(out, "controller_to_actuator", m.controller_to_actuator);
  out << YAML::EndMap;
  out << YAML::Key << "actuator" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "safe_stop_slots" << YAML::Value << m.safe_stop_slots;
  out << YAML::EndMap;
  out << YAML::Key << "run" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "scenario" << YAML::Value << config.name;
  out << YAML::Key << "slots" << YAML::Value << m.slots;
  out << YAML::Key << "seed" << YAML::Value << config.seed;
  out << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace ugv
