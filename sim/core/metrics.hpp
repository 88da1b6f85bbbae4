// Run metrics (metrics.yaml), computed from trajectory rows and per-slot
// compute times alone, so that ugv_sim and a merged distributed run report
// the same figures from the same code.
//
// Definitions:
//   position error   |p_true - p_ref| per slot (Euclidean, m)
//   heading error    |wrap(theta_true - theta_ref)| per slot (deg)
//   heading increment error  |wrap(dtheta_true - dtheta_ref)| per step (deg)
//   steady state     mean over the last `steady_state_window_s` seconds
//   settling time    the time from which the position error stays within
//                    `settling_band_m` to the end of the run
//   clearance        min over obstacles of |p_true - p_obs| - r_robot - r_obs
//   collision        a slot with negative clearance
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scenario/scenario_config.hpp"
#include "sim/core/trajectory_row.hpp"

namespace ugv {

struct Percentiles {
  double median = 0.0, mean = 0.0, p95 = 0.0, p99 = 0.0, max = 0.0;
};

/// Nearest-rank percentiles of `values`; all zero for an empty input.
Percentiles percentiles(std::vector<double> values);

struct LinkMetrics {
  long packets = 0;
  long dropped = 0;
  double packet_error_rate = 0.0;
  double analytical_packet_error_rate = 0.0;
  double mean_delay_slots = 0.0;  ///< over delivered packets
  /// A real-time distributed run only (ugv_merge fills them from the
  /// processes' figures): what the real network added on the link's two DDS
  /// hops to what the emulator did. `dropped` above counts a packet missing
  /// at its slot whatever the cause.
  /// Packets lost on the network (or more than kMaxLateSlots late).
  std::optional<long> network_dropped;
  /// Packets sent in time for their slot that arrived after its point, so
  /// they counted for a later slot.
  std::optional<long> network_late_slots;
};

/// What the path guide did (controller_guide's GuideEvent bits, summed).
struct GuideMetrics {
  long asked = 0;         ///< looks handed to the planner thread
  long adopted = 0;       ///< windows adopted, late ones included
  long adopted_late = 0;  ///< ... after their due slot (real time only)
  long late = 0;          ///< looks taken after their due slot, whatever they held
  long dropped = 0;       ///< windows no longer valid when taken
  long infeasible = 0;    ///< window solves infeasible or no better
  /// The planner thread's wall time per plan taken (guide_ms), ms.
  Percentiles planner_ms;
};

struct RunMetrics {
  double mean_position_error_m = 0.0;
  double mean_heading_error_deg = 0.0;
  double mean_heading_increment_error_deg = 0.0;
  double steady_state_position_error_m = 0.0;
  double steady_state_heading_error_deg = 0.0;
  /// From this time on the position error stays within settling_band_m
  /// (0 when it always did; the run's duration when it ends outside).
  double settling_time_s = 0.0;
  double min_clearance_m = 0.0;
  long collisions = 0;
  double position_rmse_m = 0.0;
  double heading_rmse_deg = 0.0;
  Percentiles solve_ms;
  Percentiles iterations;
  long solver_fallbacks = 0;
  long route_slots = 0;    ///< slots whose MPC targets followed a route
  long route_replans = 0;  ///< routes planned
  GuideMetrics guide;
  LinkMetrics sensor_to_controller;
  LinkMetrics controller_to_actuator;
  long safe_stop_slots = 0;
  long slots = 0;
};

struct MetricsOptions {
  double steady_state_window_s = 2.0;
  /// Band of settling_time_s, metres: the point run's "within 5 cm of the goal".
  double settling_band_m = 0.05;
};

/// The figures of a run from its rows alone (solve times: the rows'
/// controller compute_ms).
RunMetrics computeMetrics(const std::vector<TrajectoryRow>& rows, const ScenarioConfig& config,
                          const MetricsOptions& options = {});

/// metrics.yaml text (keys as documented in docs/configuration.md, "Outputs").
std::string metricsYaml(const RunMetrics& metrics, const ScenarioConfig& config);

}  // namespace ugv
