// The PID baseline of [8104807]: a unicycle PID that chases the moving
// reference point, and holds its last command through dropouts.
//
// Errors at slot k, with p the raw position, theta the heading (RawLocalizer,
// kAsCurrent: no filtering, no delay compensation) and r(t_k) the reference
// point now:
//   alpha = wrap(atan2(r_y - p_y, r_x - p_x) - theta)   heading error to r
//   e_d   = |r - p| cos(alpha)                          distance error
// e_d is the distance signed by whether r is ahead of or behind the robot: a
// robot that overshoots the point slows down or backs up rather than speeding
// on and looping back, which an unsigned distance would make it do.
//   v     = PID_d(e_d),   omega = PID_h(alpha)   (pid_axis.hpp: filtered D,
//                                               clamping anti-windup,
//                                               |v| <= V_max, |omega| <= W_max)
// There is no feed-forward of the reference's speed; in steady state the
// integral of e_d supplies it.
//
// Dropouts: the loops run only in a slot with a fresh reading (dt = the time
// since the previous run). In any other slot the last command is sent again
// and the integrators are left alone (the "hold" compensation of
// [8104807]); before the first reading that command is a standstill.
// The command is sent as a sequence of sequence_length copies, so a lost C-A
// packet also holds it at the actuator.
// No obstacle avoidance.
//
// Owns its localizer and loops; copyable, but held by pointer as a Controller.
#pragma once

#include "common/reference.hpp"
#include "common/types.hpp"
#include "controller/controller.hpp"
#include "controller/baselines/pid_axis.hpp"
#include "controller/estimation/baseline_localizer.hpp"

namespace ugv {

struct PidOptions {
  /// Sampling time, seconds; > 0.
  double ts_s = 0.01;
  /// Copies of the command per sequence sent; >= 1. The config sets the MPC
  /// horizon, so every method's actuator buffer reaches as far.
  int sequence_length = 100;
  /// On e_d (m) -> v (m/s). The defaults of both loops were first tuned by
  /// grid search on circle and eight, seeds 2-5; deploy/experiments/
  /// tune_methods.py pid (12 candidates on an obstacle-free 3 m circle and
  /// 4 m eight, seeds 101-102, never the evaluated scenarios or seeds) keeps
  /// them: 10.48 cm, the next best 10.81 cm. Both derivative gains are 0: on
  /// raw readings (0.1 m range, 2 deg bearing noise) even a filtered D term
  /// adds more noise than damping. The strong integral is what supplies the
  /// reference's speed in place of a feed-forward.
  PidGains distance{3.0, 3.0, 0.0};
  /// On alpha (rad) -> omega (rad/s).
  PidGains heading{3.0, 0.5, 0.0};
  /// Derivative low-pass time constant of both loops, seconds; >= 0. Only
  /// matters with a kd > 0.
  double derivative_filter_s = 0.05;
  /// The robot's |v| and |omega| bounds; every command is clamped into them.
  InputLimits limits;
};

enum class PidStatus {
  kUpdated,  ///< a fresh reading arrived; the loops ran
  kHeld      ///< none arrived; the last command is sent again
};

const char* toString(PidStatus status);

class PidController final : public Controller {
 public:
  /// Throws std::invalid_argument for options out of their documented range.
  /// With `ekf`, the pose comes from the paper's compensator + EKF instead
  /// of the raw localiser (an ablation; see baseline_localizer.hpp).
  PidController(const PidOptions& options, const Pose& initial_pose, const ReferenceTrajectory& reference,
                const std::optional<StateEstimatorOptions>& ekf = std::nullopt);

  ControlDecision step(Slot k, const SensorReading* fresh) override;

 private:
  PidOptions options_;
  ReferenceTrajectory reference_;
  BaselineLocalizer localizer_;
  PidAxis distance_;
  PidAxis heading_;
  Input command_;
  Slot last_update_ = 0;
};

}  // namespace ugv
