// A whole scenario as read from YAML: every component's Options, filled from
// the shared top-level keys (ts_ms, initial_pose, noise, robot) and then from
// the component's own section. Every process reads the same file and uses its
// own part, so they cannot disagree about a shared parameter.
//
// Keys are documented in docs/configuration.md ("Scenario keys"). Plain aggregate: copy
// freely.
#pragma once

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
  BaselineEstimator baseline_estimator = BaselineEstimator::kRaw;  ///< pid and lqr
};

struct RunConfig {
  RunMode mode = RunMode::kLockstep;
  /// Distributed runs: give up waiting for peers after this long (exit 3).
  double startup_timeout_s = 30.0;
};

struct ScenarioConfig {
  std::string file;  ///< where it was read from, for messages
  std::string name;  ///< label, defaults to the file's stem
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

  /// Number of slots simulated: round(duration_s / ts_s).
  Slot totalSlots() const;
};

/// Reads and validates a scenario. `overrides` are "key.path=value" strings
/// applied before validation; `seed` (if given) replaces the file's seed.
/// Throws ConfigError on any problem.
ScenarioConfig loadScenario(const std::string& file, const std::vector<std::string>& overrides = {},
                            std::optional<std::uint64_t> seed = std::nullopt);

const char* toString(ControllerAlgorithm algorithm);
const char* toString(RunMode mode);

}  // namespace ugv
