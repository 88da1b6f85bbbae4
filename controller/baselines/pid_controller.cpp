#include "controller/baselines/pid_controller.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "common/angles.hpp"

namespace ugv {

const char* toString(PidStatus status) {
  switch (status) {
    case PidStatus::kUpdated: return "updated";
    case PidStatus::kHeld: return "held";
  }
  return "?";
}

namespace {

RawLocalizerOptions localizerOptions(const PidOptions& o, const Pose& initial_pose) {
  RawLocalizerOptions l;
  l.ts_s = o.ts_s;
  l.initial_pose = initial_pose;
  l.stale = StaleHandling::kAsCurrent;
  return l;
}

PidAxisOptions axisOptions(const PidGains& gains, double limit, const PidOptions& o, bool angular) {
  return PidAxisOptions{gains, limit, o.derivative_filter_s, angular};
}

const PidOptions& checked(const PidOptions& o) {
  if (o.sequence_length < 1) throw std::invalid_argument("PidOptions: sequence_length must be >= 1");
  return o;
}

}  // namespace

PidController::PidController(const PidOptions& options, const Pose& initial_pose,
                             const ReferenceTrajectory& reference,
                             const std::optional<StateEstimatorOptions>& ekf)
    : options_(checked(options)),
      reference_(reference),
      localizer_(localizerOptions(options, initial_pose), ekf),
      distance_(axisOptions(options.distance, options.limits.max_speed, options, false)),
      heading_(axisOptions(options.heading, options.limits.max_yaw_rate, options, true)) {}

ControlDecision PidController::step(Slot k, const SensorReading* fresh) {
  ControlDecision decision;
  decision.status_code = static_cast<int>(PidStatus::kHeld);
  if (fresh) {
    localizer_.fuse(fresh->measurement, fresh->generation_slot, k);
    const Pose& p = localizer_.pose();
    const Pose r = reference_.poseAt(static_cast<double>(k) * options_.ts_s);
    const double alpha = wrapAngle(std::atan2(r.y - p.y, r.x - p.x) - p.theta);
    const double e_d = std::hypot(r.x - p.x, r.y - p.y) * std::cos(alpha);
    const double dt = static_cast<double>(k - last_update_) * options_.ts_s;
    command_ = Input{distance_.update(e_d, dt), heading_.update(alpha, dt)};
    last_update_ = k;
    decision.status_code = static_cast<int>(PidStatus::kUpdated);
  }
  decision.status = toString(static_cast<PidStatus>(decision.status_code));
  decision.estimate = localizer_.pose();
  decision.sequence = ControlSequence{k, std::vector<Input>(options_.sequence_length, command_)};
  localizer_.commit(k, decision.sequence);
  return decision;
}

}  // namespace ugv
