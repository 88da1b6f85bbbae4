// Finite-horizon discrete LQR for a time-varying linear system
//   e_{i+1} = A_i e_i + B_i du_i,   i = 0 .. N-1,
//   J = sum_i (e_i' Q e_i + du_i' R du_i) + e_N' Q_N e_N,
// solved by the backward Riccati recursion
//   P_N = Q_N
//   K_i = (R + B_i' P_{i+1} B_i)^-1 B_i' P_{i+1} A_i
//   P_i = Q + A_i' P_{i+1} (A_i - B_i K_i)
// whose optimal law is du_i = -K_i e_i. For a constant (A, B) and N -> infinity,
// P_0 and K_0 converge to the solution of the discrete algebraic Riccati
// equation (DARE), the infinite-horizon LQR.
//
// Templated on the dimensions so the controller works with fixed-size 3x2
// matrices (no allocation per step) and the tests can check scalar cases by
// hand. Header-only; pure functions.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/StdVector>

namespace ugv {

/// std::vector of fixed-size Eigen matrices (aligned storage).
template <typename T>
using AlignedVector = std::vector<T, Eigen::aligned_allocator<T>>;

/// The gains K_0 .. K_{N-1} for a.size() = b.size() = N >= 1 steps; `p0`, if
/// given, receives P_0. R + B' P B must be positive definite (R > 0 suffices
/// for Q, Q_N >= 0); otherwise std::invalid_argument.
template <int Nx, int Nu>
AlignedVector<Eigen::Matrix<double, Nu, Nx>> finiteHorizonLqr(
    const AlignedVector<Eigen::Matrix<double, Nx, Nx>>& a, const AlignedVector<Eigen::Matrix<double, Nx, Nu>>& b,
    const Eigen::Matrix<double, Nx, Nx>& q, const Eigen::Matrix<double, Nu, Nu>& r,
    const Eigen::Matrix<double, Nx, Nx>& q_terminal, Eigen::Matrix<double, Nx, Nx>* p0 = nullptr) {
  if (a.empty() || a.size() != b.size()) throw std::invalid_argument("finiteHorizonLqr: need N >= 1 A_i and B_i");
  AlignedVector<Eigen::Matrix<double, Nu, Nx>> gains(a.size());
  Eigen::Matrix<double, Nx, Nx> p = q_terminal;
  for (std::size_t i = a.size(); i-- > 0;) {
    const Eigen::Matrix<double, Nu, Nx> bt_p = b[i].transpose() * p;
    const Eigen::LLT<Eigen::Matrix<double, Nu, Nu>> llt(r + bt_p * b[i]);
    if (llt.info() != Eigen::Success) throw std::invalid_argument("finiteHorizonLqr: R + B'PB not positive definite");
    gains[i] = llt.solve(bt_p * a[i]);
    p = q + a[i].transpose() * p * (a[i] - b[i] * gains[i]);
    p = (0.5 * (p + p.transpose())).eval();  // keep it symmetric under round-off
  }
  if (p0) *p0 = p;
  return gains;
}

}  // namespace ugv
