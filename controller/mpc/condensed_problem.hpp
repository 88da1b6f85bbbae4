// The MPC's problem with its states eliminated (single shooting, or
// "condensing"): the decision vector is the K interval inputs alone,
//   w = [u_0, u_1, ..., u_{K-1}],  n = 2K,
// and the states follow from s_0 by integrateInterval, so the dynamics hold
// exactly and only the obstacle constraints remain. It has the same optimum
// as the MpcProblem it wraps: every z that meets that problem's dynamics is
// the rollout of its own inputs.
//
// Why: SLSQP's subproblem is dense, O(n^3) a step in the variables and more
// in the equality constraints. The guided grid (12 intervals) has 60
// variables and 36 dynamics equalities multiple-shooting, 24 variables and
// none condensed, which is what brings the guided solve within the real-time
// slot (docs/design.md, "Condensed solve").
//
// Gradients come from the adjoint recursion over the interval Jacobians
// A_i = d s_{i+1} / d s_i and B_i = d s_{i+1} / d u_i, with G the gradient of
// MpcProblem::cost at the rolled-out z (states and inputs taken apart):
//   lambda_K = G_{s_K},   lambda_i = G_{s_i} + A_i^T lambda_{i+1}   (i >= 1),
//   dJ/du_i = G_{u_i} + B_i^T lambda_{i+1};
// an obstacle constraint at node q has d g / d u_i = (d g / d s_q) A_{q-1} ... A_{i+1} B_i
// for i < q, and 0 beyond.
//
// Each evaluation rolls out once; NLopt asks for the cost and the
// constraints at the same point one after the other, so the last rollout is
// kept. Not thread-safe (that cache); one per solve.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "controller/mpc/mpc_problem.hpp"

namespace ugv {

class CondensedProblem {
 public:
  /// Wraps `problem`, which must outlive this object.
  explicit CondensedProblem(const MpcProblem& problem);

  int numVariables() const { return 2 * problem_.data().intervals(); }
  int numObstacleConstraints() const { return problem_.numObstacleConstraints(); }

  /// MpcProblem::cost at expand(w); fills grad (2K) when non-null.
  double cost(const double* w, double* grad);
  /// MpcProblem::obstacleConstraints at expand(w); jac is (count x 2K), row-major.
  void obstacleConstraints(const double* w, double* g, double* jac);

  /// The multiple-shooting vector z of inputs w: MpcProblem::rollout.
  std::vector<double> expand(const double* w);
  /// The inputs of z (its states are dropped).
  std::vector<double> inputsOf(const std::vector<double>& z) const;

  static int inputOffset(int interval) { return 2 * interval; }

 private:
  /// Rolls out w into z_, a_ and b_ unless w is the point last rolled out.
  void rollOut(const double* w);

  const MpcProblem& problem_;
  bool rolled_ = false;
  std::vector<double> w_;  ///< the point z_, a_ and b_ belong to
  std::vector<double> z_;
  std::vector<Eigen::Matrix3d> a_;
  std::vector<Eigen::Matrix<double, 3, 2>> b_;
  /// The multiple-shooting problem's obstacle Jacobian, reused across evaluations.
  std::vector<double> full_jacobian_;
  std::vector<double> full_gradient_;
};

}  // namespace ugv
