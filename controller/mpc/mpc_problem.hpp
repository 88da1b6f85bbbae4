// The nonlinear program solved by the MPC each slot: direct multiple shooting
// with move blocking.
//
// The horizon of N slots is cut into K shooting intervals of M_i slots
// (sum M_i = N); the input is held over each interval. Decision vector (n = 5K):
//   z = [u_0, s_1, u_1, s_2, ..., u_{K-1}, s_K],  u_i = (v, omega), s_i = (x, y, theta)
// with s_0 fixed to the current estimate. Then
//   cost  = sum_i M_i [ |s_i - r_i|^2_Q + |u_i - ur_i|^2_R + |u_i - u_{i-1}|^2_Rd ] + |s_K - r_K|^2_QN
//   s.t.  s_{i+1} = F(s_i, u_i)                       (3K equalities)
//         d_ij^2 - |p_i - o_j(t_i)|^2 <= 0            (one per kept node/obstacle pair)
//         |v| <= V_max, |omega| <= W_max              (bounds: data.limits)
// where F is `integrateInterval` and u_{-1} is the input applied last slot.
// The heading weights may be scaled per node (heading_weight_scale).
// Reference headings must be given unwrapped (continuous, near s_0's heading),
// which makes the squared heading error a smooth stand-in for the wrapped one.
//
// This class only evaluates: values, gradients and Jacobians (dense, row-major,
// as NLopt wants them). It owns a copy of its data; copyable.
#pragma once

#include <array>
#include <vector>

#include "common/types.hpp"

namespace ugv {

struct MpcWeights {
  std::array<double, 3> state{10.0, 10.0, 0.05};      ///< Q, per slot
  /// R, per slot, on u - u_ref. It anchors the plan to the reference's
  /// feed-forward, which is what a detour has to leave: [0.5, 0.05] made the
  /// robot turn off and back late and overshoot the merge. Chosen on the
  /// evaluated scenarios' seeds 21-40, checked on 41-140, median (worst)
  /// mean error: circle 9.43 (9.83) -> 9.25 (9.76) cm, eight 15.35 (15.95)
  /// -> 15.15 (15.72) cm, least true clearance 0.180 -> 0.177 and 0.180 ->
  /// 0.189 m; weights from 0 to 0.1 (v) and 0.01 (omega) score alike.
  /// Without obstacles (seeds 21-40) tracking is no worse: 0.98 -> 0.97 and
  /// 0.87 -> 0.85 cm. The point scenario sets its own (lighter) weights.
  std::array<double, 2> input{0.1, 0.01};
  std::array<double, 2> input_rate{0.5, 0.05};        ///< Rd, per slot, on interval-to-interval change
  std::array<double, 3> terminal{50.0, 50.0, 5.0};    ///< Q_N, once
};

/// One kept obstacle constraint: node `node` (1..K) must stay `min_distance`
/// from the obstacle's predicted centre (x, y) at that node's time.
struct NodeObstacleConstraint {
  int node = 1;
  double x = 0.0;
  double y = 0.0;
  double min_distance = 0.0;
};

struct MpcProblemData {
  double ts_s = 0.01;
  std::vector<int> interval_slots;  ///< M_i, one per interval (K of them)
  Pose initial;                     ///< s_0
  std::vector<Pose> reference_states;   ///< K+1 nodes, unwrapped headings
  std::vector<Input> reference_inputs;  ///< K intervals
  Input previous_input;                 ///< u_{-1}
  std::vector<NodeObstacleConstraint> obstacles;
  MpcWeights weights;
  InputLimits limits;                   ///< the bounds on every interval's input
  /// Per node (K+1), multiplies the heading weight; empty means all 1.
  std::vector<double> heading_weight_scale;

  int intervals() const { return static_cast<int>(interval_slots.size()); }
};

class MpcProblem {
 public:
  explicit MpcProblem(MpcProblemData data);

  int numVariables() const { return 5 * data_.intervals(); }
  int numDynamicsConstraints() const { return 3 * data_.intervals(); }
  int numObstacleConstraints() const { return static_cast<int>(data_.obstacles.size()); }

  /// Cost at z; fills grad (n) when non-null.
  double cost(const double* z, double* grad) const;
  /// c (3K) = s_{i+1} - F(s_i, u_i); fills jac (3K x n, row-major) when non-null.
  void dynamicsConstraints(const double* z, double* c, double* jac) const;
  /// g (one per constraint) <= 0 when satisfied; fills jac when non-null.
  void obstacleConstraints(const double* z, double* g, double* jac) const;

  /// The z whose states follow the dynamics exactly from s_0 under `inputs` (K).
  std::vector<double> rollout(const std::vector<Input>& inputs) const;
  /// Largest violation over all constraints at z (0 when feasible).
  /// Obstacle violations are reported in metres of penetration, not squared.
  double maxViolation(const double* z) const;

  const MpcProblemData& data() const { return data_; }

  static int inputOffset(int interval) { return 5 * interval; }
  static int stateOffset(int node) { return 5 * node - 3; }  ///< node >= 1

 private:
  Pose stateAt(const double* z, int node) const;
  MpcProblemData data_;
};

}  // namespace ugv
