#include "controller/estimation/baseline_localizer.hpp"

namespace ugv {

BaselineLocalizer::BaselineLocalizer(const RawLocalizerOptions& raw,
                                     const std::optional<StateEstimatorOptions>& ekf) {
  if (ekf) {
    ekf_.emplace(*ekf);
  } else {
    raw_.emplace(raw);
  }
}

bool BaselineLocalizer::fuse(const RangeBearing& z, Slot measured_at, Slot now) {
  if (ekf_) return ekf_->fuseMeasurement(z, measured_at, now).status == FuseStatus::kApplied;
  return raw_->fuse(z, measured_at, now) == LocalizeStatus::kApplied;
}

const Pose& BaselineLocalizer::pose() const { return ekf_ ? ekf_->estimate() : raw_->pose(); }

void BaselineLocalizer::commit(Slot k, const ControlSequence& sent) {
  if (ekf_) {
    ekf_->commitPlan(k, sent);
  } else {
    raw_->commit(k, sent.inputs.front());
  }
}

}  // namespace ugv
