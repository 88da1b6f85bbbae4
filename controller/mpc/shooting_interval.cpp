#include "controller/mpc/shooting_interval.hpp"

#include <cmath>

namespace ugv {

IntervalStep integrateInterval(const Pose& start, const Input& u, double ts, int slots) {
  double sum_cos = 0.0, sum_sin = 0.0;            // sum over m of cos/sin(theta_m)
  double sum_m_cos = 0.0, sum_m_sin = 0.0;        // the same weighted by m
  for (int m = 0; m < slots; ++m) {
    const double theta_m = start.theta + m * ts * u.omega;
    const double c = std::cos(theta_m), s = std::sin(theta_m);
    sum_cos += c;
    sum_sin += s;
    sum_m_cos += m * c;
    sum_m_sin += m * s;
  }
  IntervalStep step;
  step.end = Pose{start.x + ts * u.v * sum_cos, start.y + ts * u.v * sum_sin,
                  start.theta + slots * ts * u.omega};
  step.d_state = Eigen::Matrix3d::Identity();
  step.d_state(0, 2) = -ts * u.v * sum_sin;
  step.d_state(1, 2) = ts * u.v * sum_cos;
  step.d_input << ts * sum_cos, -ts * ts * u.v * sum_m_sin,
                  ts * sum_sin, ts * ts * u.v * sum_m_cos,
                  0.0, slots * ts;
  return step;
}

}  // namespace ugv
