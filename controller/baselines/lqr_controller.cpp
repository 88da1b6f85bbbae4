#include "controller/baselines/lqr_controller.hpp"

#include <cmath>
#include <stdexcept>

#include "common/angles.hpp"
#include "common/unicycle.hpp"

namespace ugv {

const char* toString(LqrStatus status) {
  switch (status) {
    case LqrStatus::kMeasured: return "measured";
    case LqrStatus::kPredicted: return "predicted";
  }
  return "?";
}

namespace {

const LqrOptions& checked(const LqrOptions& o) {
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  bool ok = o.horizon_slots >= 1 && o.limits.max_speed > 0.0 && o.limits.max_yaw_rate > 0.0;
  for (double w : o.state_weights) ok = ok && non_negative(w);
  for (double w : o.terminal_weights) ok = ok && non_negative(w);
  for (double w : o.input_weights) ok = ok && std::isfinite(w) && w > 0.0;
  if (!ok) {
    throw std::invalid_argument(
        "LqrOptions: need horizon_slots >= 1, Q, Q_N >= 0, R > 0 and positive input limits");
  }
  return o;
}

RawLocalizerOptions localizerOptions(const LqrOptions& o, const Pose& initial_pose) {
  RawLocalizerOptions l;
  l.ts_s = o.ts_s;
  l.initial_pose = initial_pose;
  l.stale = StaleHandling::kPredict;
  l.history_slots = o.history_slots;
  return l;
}

template <std::size_t N>
Eigen::Matrix<double, static_cast<int>(N), static_cast<int>(N)> diagonal(const std::array<double, N>& w) {
  return Eigen::Matrix<double, static_cast<int>(N), 1>(w.data()).asDiagonal();
}

}  // namespace

LqrController::LqrController(const LqrOptions& options, const Pose& initial_pose,
                             const ReferenceTrajectory& reference,
                             const std::optional<StateEstimatorOptions>& ekf)
    : options_(checked(options)),
      reference_(reference),
      localizer_(localizerOptions(options, initial_pose), ekf),
      q_(diagonal(options.state_weights)),
      r_(diagonal(options.input_weights)),
      q_terminal_(diagonal(options.terminal_weights)) {}

ControlDecision LqrController::step(Slot k, const SensorReading* fresh) {
  LqrStatus status = LqrStatus::kPredicted;
  if (fresh && localizer_.fuse(fresh->measurement, fresh->generation_slot, k)) {
    status = LqrStatus::kMeasured;
  }
  const int n = options_.horizon_slots;
  const double ts = options_.ts_s;
  std::vector<Pose> reference_poses(n);
  std::vector<Input> reference_inputs(n);
  AlignedVector<Eigen::Matrix3d> a(n);
  AlignedVector<Eigen::Matrix<double, 3, 2>> b(n);
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(k + i) * ts;
    reference_poses[i] = reference_.poseAt(t);
    reference_inputs[i] = reference_.inputAt(t);
    a[i] = unicycleStateJacobian(reference_poses[i], reference_inputs[i], ts);
    b[i] = unicycleInputJacobian(reference_poses[i], ts);
  }
  gains_ = finiteHorizonLqr<3, 2>(a, b, q_, r_, q_terminal_);

  ControlDecision decision;
  decision.estimate = localizer_.pose();
  decision.status_code = static_cast<int>(status);
  decision.status = toString(status);
  decision.sequence.generation_slot = k;
  decision.sequence.inputs.reserve(n);
  decision.predicted_path.reserve(n + 1);
  Pose s = decision.estimate;
  decision.predicted_path.push_back(s);
  for (int i = 0; i < n; ++i) {
    const Pose& r = reference_poses[i];
    const Eigen::Vector3d e(s.x - r.x, s.y - r.y, wrapAngle(s.theta - r.theta));
    const Eigen::Vector2d du = -gains_[i] * e;
    const Input u = options_.limits.clamp(Input{reference_inputs[i].v + du(0), reference_inputs[i].omega + du(1)});
    decision.sequence.inputs.push_back(u);
    s = stepUnicycle(s, u, ts);
    decision.predicted_path.push_back(s);
  }
  localizer_.commit(k, decision.sequence);
  return decision;
}

}  // namespace ugv
