// The LQR baseline of [nguyen2015packet]: time-varying LQR on the tracking
// error, with a predictive compensator for lost and delayed packets.
//
// Error dynamics: linearising s_{i+1} = f(s_i, u_i) (common/unicycle.hpp) at
// the reference pose r_i and feed-forward input ur_i of slot k + i gives
//   e_{i+1} = A_i e_i + B_i (u_i - ur_i),   e_i = s_i - r_i (heading wrapped),
//   A_i = df/ds(r_i, ur_i),  B_i = df/du(r_i).
// Each slot k the Riccati recursion (lqr_gains.hpp) runs backward over the
// horizon of N slots with weights Q, R and terminal Q_N, giving K_0 .. K_{N-1}.
// The reference moves, so the gains are recomputed every slot (receding
// horizon); the cost is O(N) small matrix products, well under a millisecond.
//
// Compensation:
//   measurements: RawLocalizer in kPredict mode. A reading z_j arriving at k
//     is inverted at slot j and rolled forward with the commands sent since;
//     a slot without one predicts with the last command. No filtering: the
//     reading's noise goes straight into the state.
//   commands: from the predicted state s_0 the closed loop is simulated over
//     the horizon with the nonlinear model, u_i = sat(ur_i - K_i e_i),
//     s_{i+1} = f(s_i, u_i), and the whole sequence u_0 .. u_{N-1} is sent;
//     when C-A packets are lost the actuator plays the inputs this predicted
//     for the slots that follow.
// Inputs are clamped to |v| <= V_max, |omega| <= W_max after the feedback
// (the LQR itself is unconstrained). No obstacle avoidance.
// Defaults: the weights tune_methods.py lqr picked (see LqrOptions). Weights
// as stiff as the MPC's settle in under 1 s but chase the raw readings'
// noise; much softer ones leave a weakly damped loop.
//
// Owns its localizer; copyable, but held by pointer as a Controller.
#pragma once

#include <array>

#include <Eigen/Core>

#include "common/reference.hpp"
#include "common/types.hpp"
#include "controller/controller.hpp"
#include "controller/baselines/lqr_gains.hpp"
#include "controller/estimation/baseline_localizer.hpp"

namespace ugv {

/// du = -K e for the unicycle: (v, omega) from (x, y, theta) errors.
using UnicycleGain = Eigen::Matrix<double, 2, 3>;

struct LqrOptions {
  /// Sampling time, seconds; > 0.
  double ts_s = 0.01;
  /// N: Riccati horizon and length of the sequence sent, slots; >= 1. The
  /// config defaults it to the MPC horizon.
  int horizon_slots = 100;
  /// diag(Q) on (x, y, theta) errors, per slot; >= 0. The three weights are
  /// the best of deploy/experiments/tune_methods.py lqr (12 candidates on an
  /// obstacle-free 3 m circle and 4 m eight, seeds 101-102: 1.49 cm against
  /// 1.87 cm for the former 2, 2, 0.5 / 2, 1 / 50, 50, 5), which never runs
  /// the evaluated scenarios or seeds.
  std::array<double, 3> state_weights{0.7655, 0.7655, 0.1971};
  /// diag(R) on (v, omega) deviations from the feed-forward, per slot; > 0.
  std::array<double, 2> input_weights{3.2581, 0.6687};
  /// diag(Q_N) on the error at the end of the horizon; >= 0.
  std::array<double, 3> terminal_weights{1.1048, 1.1048, 0.6722};
  /// The robot's |v| and |omega| bounds; every command is clamped into them.
  InputLimits limits;
  /// Commands kept for rolling delayed readings forward (RawLocalizerOptions).
  int history_slots = 256;
};

enum class LqrStatus {
  kMeasured,  ///< a fresh reading, rolled forward, defines the state
  kPredicted  ///< no usable reading this slot: the state is the model's prediction
};

const char* toString(LqrStatus status);

class LqrController final : public Controller {
 public:
  /// Throws std::invalid_argument for options out of their documented range.
  /// With `ekf`, the pose comes from the paper's compensator + EKF instead
  /// of the raw localiser (an ablation; see baseline_localizer.hpp).
  LqrController(const LqrOptions& options, const Pose& initial_pose, const ReferenceTrajectory& reference,
                const std::optional<StateEstimatorOptions>& ekf = std::nullopt);

  ControlDecision step(Slot k, const SensorReading* fresh) override;

  /// K_0 .. K_{N-1} of the last step (empty before the first).
  const AlignedVector<UnicycleGain>& gains() const { return gains_; }

 private:
  LqrOptions options_;
  ReferenceTrajectory reference_;
  BaselineLocalizer localizer_;
  Eigen::Matrix3d q_;
  Eigen::Matrix2d r_;
  Eigen::Matrix3d q_terminal_;
  AlignedVector<UnicycleGain> gains_;
};

}  // namespace ugv
