// Reads a scenario YAML into ScenarioConfig. Defaults are the paper's nominal
// parameters; see docs/configuration.md "Scenario keys" for every key.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "common/angles.hpp"
#include "common/atomic_file.hpp"
#include "channel/link_emulator.hpp"
#include "controller/estimation/expected_input.hpp"
#include "scenario/link_section.hpp"
#include "scenario/scenario_config.hpp"
#include "scenario/yaml_section.hpp"

namespace ugv {

namespace {

Pose readPose(const YamlSection& s, const Pose& fallback) {
  const Pose pose{s.number("x", fallback.x), s.number("y", fallback.y),
                  degToRad(s.number("theta_deg", radToDeg(fallback.theta)))};
  s.finish();
  return pose;
}

ReferenceOptions readReference(const YamlSection& s, double duration_s) {
  ReferenceOptions r;
  const std::string kind = s.choice("type", "circle", {"circle", "eight", "point"});
  r.kind = *parseReferenceKind(kind);
  r.radius_m = s.number("radius_m", r.radius_m, Range::positive());
  r.period_s = s.number("period_s", duration_s, Range::positive());
  r.goal = readPose(s.section("goal"), r.goal);
  s.finish();
  return r;
}

std::vector<Obstacle> readObstacles(const YamlSection& s) {
  std::vector<Obstacle> obstacles;
  std::int32_t id = 0;
  for (const YamlSection& o : s.list("static")) {
    obstacles.push_back(Obstacle{id++, o.requiredNumber("x"), o.requiredNumber("y"), 0.0, 0.0,
                                 o.requiredNumber("radius_m", Range::positive())});
    o.finish();
  }
  for (const YamlSection& o : s.list("moving")) {
    obstacles.push_back(Obstacle{id++, o.requiredNumber("x"), o.requiredNumber("y"),
                                 degToRad(o.requiredNumber("heading_deg")),
                                 o.requiredNumber("speed_mps", Range::nonNegative()),
                                 o.requiredNumber("radius_m", Range::positive())});
    o.finish();
  }
  s.finish();
  return obstacles;
}

void readRejoin(const YamlSection& s, RejoinOptions& rejoin) {
  rejoin.trust.min_fused_readings =
      static_cast<int>(s.integer("min_fused_readings", rejoin.trust.min_fused_readings, 1, 1000000));
  rejoin.trust.max_position_std_m = s.number("max_position_std_m", rejoin.trust.max_position_std_m, Range::positive());
  rejoin.informed_min_fused_readings = static_cast<int>(
      s.integer("informed_min_fused_readings", rejoin.informed_min_fused_readings, 1, 1000000));
  rejoin.position_std_m = s.number("prior_position_std_m", rejoin.position_std_m, Range::positive());
  rejoin.heading_std_rad =
      s.number("known_heading_std_deg", rejoin.heading_std_rad * 180.0 / kPi, Range::positive()) * kPi / 180.0;
  s.finish();
}

void readEkf(const YamlSection& s, EkfOptions& ekf) {
  const auto initial = s.numbers("initial_std", {ekf.initial_std[0], ekf.initial_std[1], ekf.initial_std[2]},
                                 Range::positive());
  ekf.initial_std = {initial[0], initial[1], initial[2]};
  const auto process = s.numbers("process_noise_std", {ekf.process_speed_std, ekf.process_yaw_rate_std},
                                 Range::nonNegative());
  ekf.process_speed_std = process[0];
  ekf.process_yaw_rate_std = process[1];
  const auto measurement = s.numbers("measurement_noise_std", {ekf.range_std, ekf.bearing_std},
                                     Range::positive());
  ekf.range_std = measurement[0];
  ekf.bearing_std = measurement[1];
  const auto proportional = s.numbers("input_proportional_std",
                                      {ekf.input_proportional_std[0], ekf.input_proportional_std[1]},
                                      Range::nonNegative());
  ekf.input_proportional_std = {proportional[0], proportional[1]};
  ekf.min_bearing_range_m = s.number("min_bearing_range_m", ekf.min_bearing_range_m, Range::nonNegative());
  ekf.min_range_m = s.number("min_range_m", ekf.min_range_m, Range::nonNegative());
  ekf.outlier_gate_probability =
      s.number("outlier_gate_probability", ekf.outlier_gate_probability, Range::between(0.0, 0.999999));
  ekf.max_consecutive_outliers = static_cast<int>(
      s.integer("max_consecutive_outliers", ekf.max_consecutive_outliers, 0, 1000000));
  s.finish();
}

template <std::size_t N>
std::array<double, N> readWeights(const YamlSection& s, const std::string& key,
                                  const std::array<double, N>& fallback) {
  const auto values = s.numbers(key, std::vector<double>(fallback.begin(), fallback.end()),
                                Range::nonNegative());
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = values[i];
  return out;
}

void readRoute(const YamlSection& s, RoutePlannerOptions& route, const InputLimits& limits) {
  route.enabled = s.boolean("enabled", route.enabled);
  route.look_ahead_s = s.number("look_ahead_s", route.look_ahead_s, Range::between(0.1, 60.0));
  route.step_s = s.number("step_s", route.step_s, Range::between(0.01, 10.0));
  route.grid_m = s.number("grid_m", route.grid_m, Range::between(0.01, 10.0));
  route.margin_m = s.number("margin_m", route.margin_m, Range::nonNegative());
  route.terminal_weight_s = s.number("terminal_weight_s", route.terminal_weight_s, Range::nonNegative());
  route.replan_every_slots =
      static_cast<int>(s.integer("replan_every_slots", route.replan_every_slots, 1, 100000));
  route.deviation_m = s.number("deviation_m", route.deviation_m, Range::positive());
  route.pull_clearance_m = s.number("pull_clearance_m", route.pull_clearance_m, Range::between(-1.0, 1.0));
  // Below one cell per step the route's point robot cannot move; beyond
  // seven, every cell weighs more than 150 moves per step.
  const double reach = route.reachCells(limits.max_speed);
  if (reach < 1.0 || reach > 7.0) {
    throw s.error("step_s", "expected max_speed_mps * step_s / grid_m between 1 and 7 cells, got " +
                                std::to_string(reach));
  }
  // Every step keeps a layer of (2 reach steps + 1)^2 cells: bound the memory
  // (at most about 260 MB) and the time of one plan.
  if (route.steps() > 100) {
    throw s.error("look_ahead_s", "expected at most 100 steps of step_s, got " + std::to_string(route.steps()));
  }
  const long side = route.gridSide(limits.max_speed);
  if (side > 801) {
    throw s.error("grid_m", "expected a route grid of at most 801 cells a side (2 max_speed_mps look_ahead_s / "
                            "grid_m), got " + std::to_string(side));
  }
  s.finish();
}

void readPathGuide(const YamlSection& s, PathGuideOptions& path) {
  path.enabled = s.boolean("enabled", path.enabled);
  path.look_ahead_s = s.number("look_ahead_s", path.look_ahead_s, Range::between(0.1, 30.0));
  path.off_reference_m = s.number("off_reference_m", path.off_reference_m, Range::positive());
  path.lead_s = s.number("lead_s", path.lead_s, Range::between(0.0, 10.0));
  path.trail_s = s.number("trail_s", path.trail_s, Range::between(0.0, 10.0));
  path.check_every_slots = static_cast<int>(s.integer("check_every_slots", path.check_every_slots, 1, 100000));
  path.replan_deviation_m = s.number("replan_deviation_m", path.replan_deviation_m, Range::positive());
  path.obstacle_change_m = s.number("obstacle_change_m", path.obstacle_change_m, Range::positive());
  path.feed_forward = s.boolean("feed_forward", path.feed_forward);
  path.rollout_stride_slots =
      static_cast<int>(s.integer("rollout_stride_slots", path.rollout_stride_slots, 1, 100));
  path.rollout_fine_grid = s.boolean("rollout_fine_grid", path.rollout_fine_grid);
  path.interval_slots_in_windows_only = s.boolean("interval_slots_in_windows_only", path.interval_slots_in_windows_only);
  path.planner.latency_slots =
      static_cast<int>(s.integer("latency_slots", path.planner.latency_slots, 0, 100000));
  if (s.has("max_interval_slots")) {
    throw s.error("max_interval_slots", "a key replaced by " + s.keyPath("interval_slots") +
                                            " (the shooting intervals while the guide is on)");
  }
  const auto grid = s.integerOrList("interval_slots", 1, 2000);
  path.interval_slots = grid ? std::vector<int>(grid->begin(), grid->end()) : std::vector<int>{};
  PathWindowOptions& window = path.window;
  window.block_slots = static_cast<int>(s.integer("block_slots", window.block_slots, 1, 1000));
  window.constraint_stride_slots =
      static_cast<int>(s.integer("constraint_stride_slots", window.constraint_stride_slots, 1, 1000));
  window.max_evaluations = static_cast<int>(s.integer("max_evaluations", window.max_evaluations, 1, 100000));
  window.near_m = s.number("near_m", window.near_m, Range::positive());
  window.relative_tolerance =
      s.number("relative_tolerance", window.relative_tolerance, Range::between(1e-14, 0.1));
  s.finish();
}

// Keys of controller.mpc that were renamed: `motion_primitives` switched the
// warm starts' primitives and, unsaid, the fallback pool's; the detour
// guide's keys now form a section with the same `enabled` switch as the
// route's. An old name is an error that names the new one.
void rejectRenamedKeys(const YamlSection& s) {
  if (s.has("motion_primitives")) {
    throw s.error("motion_primitives", "a key renamed to " + s.keyPath("warm_start.motion_primitives") +
                                           " (the seeds of SQP) and " + s.keyPath("fallback.motion_primitives") +
                                           " (the pool a failed solve falls back on)");
  }
  for (const char* key : {"guidance", "margin_m", "lead_angle_deg"}) {
    const std::string old_key = std::string("detour_") + key;
    const std::string new_key = std::string("detour.") + (old_key == "detour_guidance" ? "enabled" : key);
    if (s.has(old_key)) throw s.error(old_key, "a key renamed to " + s.keyPath(new_key));
  }
}

void readMpc(const YamlSection& s, MpcOptions& mpc) {
  MpcProblemOptions& problem = mpc.problem;
  problem.horizon_slots = static_cast<int>(s.integer("horizon_slots", problem.horizon_slots, 1, 2000));
  // One integer: uniform intervals of that many slots; a list: the intervals.
  const auto grid = s.integerOrList("interval_slots", 1, 2000);
  if (grid && grid->size() == 1) {
    if (problem.horizon_slots % (*grid)[0] != 0) {
      throw s.error("interval_slots", "expected a divisor of horizon_slots (" +
                                          std::to_string(problem.horizon_slots) + "), got " +
                                          std::to_string((*grid)[0]));
    }
    problem.interval_slots.assign(problem.horizon_slots / (*grid)[0], static_cast<int>((*grid)[0]));
  } else if (grid) {
    std::int64_t sum = 0;
    for (std::int64_t m : *grid) sum += m;
    if (sum != problem.horizon_slots) {
      throw s.error("interval_slots", "expected intervals summing to horizon_slots (" +
                                          std::to_string(problem.horizon_slots) + "), got a sum of " +
                                          std::to_string(sum));
    }
    problem.interval_slots.assign(grid->begin(), grid->end());
  } else {
    problem.interval_slots = defaultShootingGrid(problem.horizon_slots);
  }
  MpcWeights& weights = problem.weights;
  weights.state = readWeights(s, "state_weights", weights.state);
  weights.input = readWeights(s, "input_weights", weights.input);
  weights.input_rate = readWeights(s, "input_rate_weights", weights.input_rate);
  weights.terminal = readWeights(s, "terminal_weights", weights.terminal);
  problem.obstacle_prune_margin_m =
      s.number("obstacle_prune_margin_m", problem.obstacle_prune_margin_m, Range::nonNegative());
  problem.heading_relief_distance_m =
      s.number("heading_relief_distance_m", problem.heading_relief_distance_m, Range::nonNegative());
  problem.park_align_on_m = s.number("park_align_on_m", problem.park_align_on_m, Range::nonNegative());
  problem.park_align_off_m = s.number("park_align_off_m", problem.park_align_off_m, Range::nonNegative());
  if (problem.park_align_on_m > 0.0 && problem.park_align_off_m >= problem.park_align_on_m) {
    // The alignment must release nearer the goal than it engages.
    throw s.error("park_align_off_m", "expected less than park_align_on_m (" +
                                          std::to_string(problem.park_align_on_m) + ")");
  }
  SlsqpOptions& solver = mpc.solver;
  solver.max_evaluations = static_cast<int>(s.integer("max_evaluations", solver.max_evaluations, 1, 100000));
  solver.relative_tolerance = s.number("relative_tolerance", solver.relative_tolerance, Range::between(1e-12, 0.1));
  solver.max_time_ms = s.number("max_solve_time_ms", solver.max_time_ms, Range::nonNegative());
  solver.acceptance_tolerance = s.number("acceptance_tolerance", solver.acceptance_tolerance, Range::positive());
  solver.polish = s.boolean("polish", solver.polish);
  solver.formulation = s.choice("formulation", toString(solver.formulation), {"condensed", "multiple_shooting"}) ==
                               "condensed"
                           ? SlsqpFormulation::kCondensed
                           : SlsqpFormulation::kMultipleShooting;
  rejectRenamedKeys(s);
  const YamlSection warm_start = s.section("warm_start");
  mpc.warm_start.motion_primitives = warm_start.boolean("motion_primitives", mpc.warm_start.motion_primitives);
  mpc.warm_start.advanced_plan = warm_start.boolean("advanced_plan", mpc.warm_start.advanced_plan);
  warm_start.finish();
  const YamlSection fallback = s.section("fallback");
  mpc.fallback.motion_primitives = fallback.boolean("motion_primitives", mpc.fallback.motion_primitives);
  fallback.finish();
  const YamlSection detour_section = s.section("detour");
  DetourGuideOptions& detour = mpc.guidance.detour;
  detour.enabled = detour_section.boolean("enabled", detour.enabled);
  detour.margin_m = detour_section.number("margin_m", detour.margin_m, Range::nonNegative());
  detour.lead_angle_rad = degToRad(
      detour_section.number("lead_angle_deg", radToDeg(detour.lead_angle_rad), Range::between(1.0, 90.0)));
  detour_section.finish();
  readRoute(s.section("route"), mpc.guidance.route, mpc.limits);
  readPathGuide(s.section("path"), mpc.guidance.path);
  s.finish();
}

void readUncertaintyMargin(const YamlSection& s, UncertaintyMarginOptions& margin) {
  margin.enabled = s.boolean("enabled", margin.enabled);
  margin.sigmas = s.number("sigmas", margin.sigmas, Range::between(0.0, 10.0));
  margin.max_margin_m = s.number("max_margin_m", margin.max_margin_m, Range::between(0.0, 1.0));
  s.finish();
}

constexpr ControllerAlgorithm kAlgorithms[] = {ControllerAlgorithm::kMpc, ControllerAlgorithm::kMpcBasic,
                                               ControllerAlgorithm::kMpcBasicGuided,
                                               ControllerAlgorithm::kPid, ControllerAlgorithm::kLqr};

ControllerAlgorithm readAlgorithm(const YamlSection& s) {
  std::vector<std::string> names;
  for (ControllerAlgorithm a : kAlgorithms) names.emplace_back(toString(a));
  const std::string name = s.choice("algorithm", "mpc", names);
  return *std::find_if(std::begin(kAlgorithms), std::end(kAlgorithms),
                       [&](ControllerAlgorithm a) { return name == toString(a); });
}

PidGains readPidGains(const YamlSection& s, const std::string& key, const PidGains& fallback) {
  const auto g = s.numbers(key, {fallback.kp, fallback.ki, fallback.kd}, Range::nonNegative());
  return PidGains{g[0], g[1], g[2]};
}

void readPid(const YamlSection& s, PidOptions& pid) {
  pid.distance = readPidGains(s, "distance_gains", pid.distance);
  pid.heading = readPidGains(s, "heading_gains", pid.heading);
  pid.derivative_filter_s = s.number("derivative_filter_s", pid.derivative_filter_s, Range::between(0.0, 10.0));
  s.finish();
}

void readLqr(const YamlSection& s, LqrOptions& lqr) {
  lqr.horizon_slots = static_cast<int>(s.integer("horizon_slots", lqr.horizon_slots, 1, 2000));
  lqr.state_weights = readWeights(s, "state_weights", lqr.state_weights);
  // R must be positive definite for the Riccati recursion.
  const auto input = s.numbers("input_weights", {lqr.input_weights[0], lqr.input_weights[1]}, Range::positive());
  lqr.input_weights = {input[0], input[1]};
  lqr.terminal_weights = readWeights(s, "terminal_weights", lqr.terminal_weights);
  s.finish();
}

}  // namespace

const char* toString(ControllerAlgorithm algorithm) {
  switch (algorithm) {
    case ControllerAlgorithm::kMpc: return "mpc";
    case ControllerAlgorithm::kMpcBasic: return "mpc_basic";
    case ControllerAlgorithm::kMpcBasicGuided: return "mpc_basic_guided";
    case ControllerAlgorithm::kPid: return "pid";
    case ControllerAlgorithm::kLqr: return "lqr";
  }
  return "?";
}

const char* toString(RunMode mode) {
  return mode == RunMode::kLockstep ? "lockstep" : "realtime";
}

void writeEffectiveConfig(const std::string& directory, const ScenarioConfig& config) {
  writeFileAtomically((std::filesystem::path(directory) / kEffectiveConfigFile).string(), config.effective_yaml);
}

Slot ScenarioConfig::totalSlots() const { return std::llround(duration_s / ts_s); }

namespace {

ScenarioConfig readScenario(const std::vector<std::string>& files, const std::vector<std::string>& overrides,
                            std::optional<std::uint64_t> seed) {
  const LayeredDocument document = loadLayers(files, overrides);
  YAML::Node expanded(YAML::NodeType::Map);
  const YamlSection top(document.root, document.origins, expanded);

  ScenarioConfig c;
  c.files = files;
  c.name = top.text("name", std::filesystem::path(files.front()).stem().string());
  c.seed = static_cast<std::uint64_t>(top.integer("seed", 1, 0, INT64_MAX));
  if (seed) c.seed = *seed;
  top.record("seed", std::to_string(c.seed));
  c.duration_s = top.number("duration_s", c.duration_s, Range::positive());
  c.ts_s = top.number("ts_ms", 10.0, Range::between(0.1, 1000.0)) * 1e-3;
  c.reference = readReference(top.section("reference"), c.duration_s);

  c.plant.ts_s = c.ts_s;
  c.plant.initial_pose = readPose(top.section("initial_pose"), Pose{});

  const YamlSection robot = top.section("robot");
  c.robot.radius_m = robot.number("radius_m", c.robot.radius_m, Range::positive());
  c.robot.safety_radius_m = robot.number("safety_radius_m", c.robot.safety_radius_m, Range::positive());
  InputLimits& limits = c.robot.limits;
  limits.max_speed = robot.number("max_speed_mps", limits.max_speed, Range::positive());
  limits.max_yaw_rate = degToRad(robot.number("max_yaw_rate_dps", radToDeg(limits.max_yaw_rate), Range::positive()));
  c.robot.command_timeout_ms =
      robot.number("command_timeout_ms", c.robot.command_timeout_ms, Range::between(0.0, 1e4));
  robot.finish();
  if (c.robot.safety_radius_m < c.robot.radius_m) {
    throw robot.error("safety_radius_m", "expected >= robot.radius_m (" + std::to_string(c.robot.radius_m) + ")");
  }

  const YamlSection noise = top.section("noise");
  c.plant.input_speed_noise_std = noise.number("input_speed_std_mps", c.plant.input_speed_noise_std, Range::nonNegative());
  c.plant.input_yaw_rate_noise_std =
      noise.number("input_yaw_rate_std_radps", c.plant.input_yaw_rate_noise_std, Range::nonNegative());
  c.sensor.range_noise_std = noise.number("range_std_m", c.sensor.range_noise_std, Range::nonNegative());
  c.sensor.bearing_noise_std = noise.number("bearing_std_rad", c.sensor.bearing_noise_std, Range::nonNegative());
  noise.finish();

  c.obstacles = readObstacles(top.section("obstacles"));

  const YamlSection channel = top.section("channel");
  LinkOptions c2a_defaults;
  c2a_defaults.snr_db = 20.0;
  c2a_defaults.max_delay_slots = static_cast<int>(std::lround(0.010 / c.ts_s));
  LinkOptions s2c_defaults;
  s2c_defaults.max_delay_slots = static_cast<int>(std::lround(0.050 / c.ts_s));
  c.sensor_to_controller = readLink(channel.section("sensor_to_controller"), s2c_defaults, c.ts_s);
  c.controller_to_actuator = readLink(channel.section("controller_to_actuator"), c2a_defaults, c.ts_s);
  channel.finish();

  const YamlSection controller = top.section("controller");
  c.controller.algorithm = readAlgorithm(controller);
  c.controller.baseline_estimator =
      controller.choice("baseline_estimator", "raw", {"raw", "ekf"}) == "ekf" ? BaselineEstimator::kEkf
                                                                             : BaselineEstimator::kRaw;
  StateEstimatorOptions& est = c.controller.estimator;
  est.compensation = *parseCompensationMode(controller.choice("compensation", "paper", {"paper", "none", "replay"}));
  est.fuse_older_readings = controller.boolean("fuse_older_readings", est.fuse_older_readings);
  if (controller.boolean("expected_actuation", true)) {
    // A few lags beyond the delay bound carry the mass that losses push back.
    const LinkOptions& c2a = c.controller_to_actuator;
    est.actuation_lag_probabilities =
        actuationLagProbabilities(analyticalPacketErrorRate(c2a), c2a.max_delay_slots, c2a.max_delay_slots + 4);
  }
  est.ekf.ts_s = c.ts_s;
  est.ekf.initial_pose = c.plant.initial_pose;
  est.ekf.process_speed_std = c.plant.input_speed_noise_std;
  est.ekf.process_yaw_rate_std = c.plant.input_yaw_rate_noise_std;
  est.ekf.range_std = std::max(c.sensor.range_noise_std, 1e-6);
  est.ekf.bearing_std = std::max(c.sensor.bearing_noise_std, 1e-6);
  readEkf(controller.section("ekf"), est.ekf);
  MpcOptions& mpc = c.controller.mpc;
  mpc.limits = c.robot.limits;
  mpc.problem.ts_s = c.ts_s;
  mpc.problem.safety_radius = c.robot.safety_radius_m;
  readMpc(controller.section("mpc"), mpc);
  readUncertaintyMargin(controller.section("uncertainty_margin"), c.controller.uncertainty_margin);
  // The baselines share the robot's limits and the MPC's horizon, so every
  // method sends sequences of the same length within the same bounds.
  PidOptions& pid = c.controller.pid;
  pid.ts_s = c.ts_s;
  pid.sequence_length = mpc.problem.horizon_slots;
  pid.limits = c.robot.limits;
  readPid(controller.section("pid"), pid);
  LqrOptions& lqr = c.controller.lqr;
  lqr.ts_s = c.ts_s;
  lqr.horizon_slots = mpc.problem.horizon_slots;
  lqr.limits = c.robot.limits;
  readLqr(controller.section("lqr"), lqr);
  readRejoin(controller.section("rejoin"), c.controller.rejoin);
  controller.finish();

  // Between shooting nodes robot and obstacle close in by at most
  // M Ts (V_max + v_obs); half of that must fit in the margin between the
  // safety radius and the body, or a plan could clip an obstacle between nodes.
  double fastest_obstacle = 0.0;
  for (const Obstacle& o : c.obstacles) fastest_obstacle = std::max(fastest_obstacle, o.speed);
  const auto checkBetweenNodes = [&](const std::vector<int>& grid, const std::string& key) {
    if (grid.empty()) return;
    const int longest_interval = *std::max_element(grid.begin(), grid.end());
    const double between_nodes =
        0.5 * longest_interval * c.ts_s * (c.robot.limits.max_speed + fastest_obstacle);
    if (between_nodes >= c.robot.safety_radius_m - c.robot.radius_m) {
      throw ConfigError(document.origins->of(key).label, key,
                        "expected interval_slots * ts * (max speed + fastest obstacle) / 2 < "
                        "safety_radius_m - radius_m; got " + std::to_string(between_nodes) + " m >= " +
                            std::to_string(c.robot.safety_radius_m - c.robot.radius_m) + " m");
    }
  };
  checkBetweenNodes(mpc.problem.interval_slots, "controller.mpc.interval_slots");
  checkBetweenNodes(mpc.guidance.path.interval_slots, "controller.mpc.path.interval_slots");

  const YamlSection actuator = top.section("actuator");
  c.actuator.on_exhausted = actuator.choice("on_buffer_exhausted", "safe_stop", {"safe_stop", "hold_last"}) ==
                                    "safe_stop"
                                ? BufferExhaustedPolicy::kSafeStop
                                : BufferExhaustedPolicy::kHoldLast;
  c.actuator.limits = c.robot.limits;
  actuator.finish();

  const YamlSection run = top.section("run");
  c.run.mode = run.choice("mode", "lockstep", {"lockstep", "realtime"}) == "lockstep" ? RunMode::kLockstep
                                                                                       : RunMode::kRealtime;
  c.run.startup_timeout_s = run.number("startup_timeout_s", c.run.startup_timeout_s, Range::positive());
  c.run.realtime_priority = static_cast<int>(run.integer("realtime_priority", c.run.realtime_priority, 0, 99));
  c.run.max_deadline_miss_fraction =
      run.number("max_deadline_miss_fraction", c.run.max_deadline_miss_fraction, Range::between(0.0, 1.0));
  c.run.peer_timeout_s = run.number("peer_timeout_s", c.run.peer_timeout_s, Range::between(0.5, 3600.0));
  run.finish();

  const YamlSection foxglove = top.section("foxglove");
  c.foxglove.mcap = foxglove.boolean("mcap", c.foxglove.mcap);
  c.foxglove.telemetry = foxglove.boolean("telemetry", c.foxglove.telemetry);
  foxglove.finish();

  top.finish();
  YAML::Emitter out;
  out << expanded;
  c.effective_yaml = std::string(out.c_str()) + "\n";
  return c;
}

}  // namespace

ScenarioConfig loadScenario(const std::vector<std::string>& files, const std::vector<std::string>& overrides,
                            std::optional<std::uint64_t> seed) {
  try {
    return readScenario(files, overrides, seed);
  } catch (const YAML::Exception& e) {
    // yaml-cpp's own errors (e.g. a key whose name is not a scalar) still name the file.
    std::string names;
    for (const std::string& file : files) names += (names.empty() ? "" : ", ") + file;
    throw ConfigError(names, "", std::string("malformed YAML structure (") + e.what() + ")");
  }
}

ScenarioConfig loadScenario(const std::string& file, const std::vector<std::string>& overrides,
                            std::optional<std::uint64_t> seed) {
  return loadScenario(std::vector<std::string>{file}, overrides, seed);
}

}  // namespace ugv
