// A whole scenario as read from YAML: every component's Options, filled from
// the shared top-level keys (ts_ms, initial_pose, noise, robot) and then from
// the component's own section. Every process reads the same file and uses its
// own part, so they cannot disagree about a shared parameter.
//
// Keys are documented in docs/configuration.md ("Scenario keys"). Plain aggregate: copy
// freely.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "actuator/actuator_logic.hpp"
#include "channel/link_emulator.hpp"
#include "common/reference.hpp"
#include "common/types.hpp"
#include "controller/baselines/lqr_controller.hpp"
#include "controller/mpc/mpc_planner.hpp"
#include "controller/baselines/pid_controller.hpp"
#include "controller/estimation/estimate_trust.hpp"
#include "controller/estimation/state_estimator.hpp"
#include "controller/mpc/uncertainty_margin.hpp"
#include "sensor/beacon_sensor.hpp"
#include "sensor/plant.hpp"

namespace ugv {

/// controller.algorithm: the paper's scheme or one of its baselines.
enum class ControllerAlgorithm {
  kMpc,       ///< "mpc": EKF + compensator + MPC (MpcController)
  /// "mpc_basic": the MPC of [mao2020robust] as the paper compares against
  /// it: raw measurements, no compensation, and none of the guidance the
  /// cited method lacks (no route planner, detour guide or motion primitives).
  kMpcBasic,
  /// "mpc_basic_guided": mpc_basic with this project's guidance (route
  /// planner, detour guide, motion primitives), i.e. mpc without its EKF
  /// and compensation.
  kMpcBasicGuided,
  kPid,       ///< "pid": PID with hold-last [8104807]
  kLqr        ///< "lqr": time-varying LQR with predictive compensator [nguyen2015packet]
};
enum class RunMode { kLockstep, kRealtime };
/// controller.baseline_estimator: where pid and lqr take their pose from.
enum class BaselineEstimator {
  kRaw,  ///< "raw": the raw reading, heading dead-reckoned (the paper's baselines)
  kEkf   ///< "ekf": the paper's compensator + EKF (an ablation)
};

struct RobotConfig {
  /// Body radius, metres; collisions and clearance are measured with it. Paper: 0.34.
  double radius_m = 0.34;
  /// Radius the MPC keeps from obstacle edges. Paper: 0.54.
  double safety_radius_m = 0.54;
  /// robot.max_speed_mps, robot.max_yaw_rate_dps: copied into every
  /// component that plans, clamps or checks inputs.
  InputLimits limits;
  /// robot.command_timeout_ms: how long the vehicle's base drives on with its
  /// last input when none came for a slot (SensorStation; in real time an
  /// input that reached the plant after its step), before it stops, as a
  /// base's command timeout does (ROS's diff-drive controller holds its last
  /// command for 0.5 s). 0 stops at once. A stop costs the estimate what the
  /// vehicle would have driven (1 cm a slot at 1 m/s), which the controller,
  /// expecting its input applied, takes seconds to see. Default 100 ms.
  double command_timeout_ms = 100.0;
  /// The timeout in whole slots of `ts_s`.
  int commandHoldSlots(double ts_s) const {
    return static_cast<int>(std::floor(command_timeout_ms / (ts_s * 1e3) + 1e-9));
  }
};

/// Every algorithm's options are read (and validated) whichever is selected,
/// so a scenario stays valid when only controller.algorithm is overridden.
struct ControllerConfig {
  ControllerAlgorithm algorithm = ControllerAlgorithm::kMpc;
  StateEstimatorOptions estimator;  ///< mpc only
  MpcOptions mpc;                   ///< mpc and mpc_basic
  UncertaintyMarginOptions uncertainty_margin;  ///< mpc only: it needs the EKF's covariance
  PidOptions pid;
  LqrOptions lqr;
  /// mpc only: a controller joining a run under way (a restart) holds the
  /// vehicle until its estimate is trustworthy (estimate_trust.hpp).
  RejoinOptions rejoin;
  BaselineEstimator baseline_estimator = BaselineEstimator::kRaw;  ///< pid and lqr
};

struct RunConfig {
  RunMode mode = RunMode::kLockstep;
  /// Distributed runs: give up waiting for peers after this long (exit 3).
  double startup_timeout_s = 30.0;
  /// Real time: the SCHED_FIFO priority (1..99) every process and all its
  /// threads (DDS included) run at, so that the slots hold on a host busy
  /// with other work, the controller one below (its solve must not hold up
  /// the others' hops); 0 keeps the normal scheduler. Needs root or
  /// CAP_SYS_NICE / an RLIMIT_RTPRIO; without, the process warns and runs
  /// normally. The kernel keeps 5 % of every core for others
  /// (sched_rt_runtime_us), and every process sleeps between its points of
  /// the slot, so a low priority starves nothing. Default: 10.
  int realtime_priority = 10;
  /// Real time: a process that misses more than this fraction of its slots'
  /// deadlines makes the run degraded (realtime.degraded and
  /// realtime.degraded_reason in metrics.yaml, a warning, exit 6 from
  /// run_scenario.sh). In [0, 1]. Default: 0.01.
  double max_deadline_miss_fraction = 0.01;
  /// Distributed runs: a peer silent for longer than this is lost (lock-step:
  /// exit 4; real time: logged, and a restarted process of its role may take
  /// over), and a process that was itself frozen for longer says so instead
  /// of blaming its peers. Seconds, 0.5..3600: peers announce themselves
  /// every 0.2 s, so a shorter limit would take scheduling hiccups for losses.
  double peer_timeout_s = 2.5;
};

/// What a run shows in Foxglove (docs/configuration.md, "foxglove").
struct FoxgloveConfig {
  /// ugv_sim and ugv_merge write run.mcap into the run folder.
  bool mcap = true;
  /// The distributed processes publish the telemetry topics
  /// (idl/ugv_telemetry.idl) that ugv_monitor --foxglove serves.
  bool telemetry = true;
};

struct ScenarioConfig {
  std::vector<std::string> files;  ///< the layers it was read from, in order
  std::string name;  ///< label, defaults to the first file's stem
  std::uint64_t seed = 1;
  double duration_s = 50.0;
  double ts_s = 0.01;

  ReferenceOptions reference;
  RobotConfig robot;
  PlantOptions plant;
  BeaconSensorOptions sensor;
  std::vector<Obstacle> obstacles;  ///< at slot 0; static ones have speed 0
  LinkOptions sensor_to_controller;
  LinkOptions controller_to_actuator;
  ControllerConfig controller;
  ActuatorOptions actuator;
  RunConfig run;
  FoxgloveConfig foxglove;

  /// The fully expanded effective configuration as YAML: every key with the
  /// value in force (defaults included, the seed the run uses, paths
  /// resolved). Loading it alone gives the same configuration bit for bit;
  /// runs write it as config.yaml and the run id hashes it.
  std::string effective_yaml;

  /// Number of slots simulated: round(duration_s / ts_s).
  Slot totalSlots() const;
};

/// Reads and validates a scenario layered from `files` (later files
/// override earlier ones key by key, see loadLayers()). `overrides` are
/// "key.path=value" strings applied after the files, before validation;
/// `seed` (if given) replaces the files' seed. Throws ConfigError on any
/// problem, naming the file (or --set) that introduced the key.
ScenarioConfig loadScenario(const std::vector<std::string>& files, const std::vector<std::string>& overrides = {},
                            std::optional<std::uint64_t> seed = std::nullopt);
/// One file.
ScenarioConfig loadScenario(const std::string& file, const std::vector<std::string>& overrides = {},
                            std::optional<std::uint64_t> seed = std::nullopt);

/// The file every run folder gets: effective_yaml.
inline constexpr const char* kEffectiveConfigFile = "config.yaml";
/// Writes `config`'s effective_yaml to <directory>/config.yaml (atomically;
/// several processes of one run may write the same, identical file).
void writeEffectiveConfig(const std::string& directory, const ScenarioConfig& config);

const char* toString(ControllerAlgorithm algorithm);
const char* toString(RunMode mode);

}  // namespace ugv
