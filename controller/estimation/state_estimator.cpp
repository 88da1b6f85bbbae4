#include "controller/estimation/state_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

#include <spdlog/spdlog.h>

#include "common/validity.hpp"
#include "common/angles.hpp"
#include "common/unicycle.hpp"
#include "common/beacon_model.hpp"
#include "controller/estimation/expected_input.hpp"

namespace ugv {

std::optional<CompensationMode> parseCompensationMode(std::string_view name) {
  for (CompensationMode mode :
       {CompensationMode::kPaper, CompensationMode::kNone, CompensationMode::kReplay}) {
    if (name == toString(mode)) return mode;
  }
  return std::nullopt;
}

std::string_view toString(CompensationMode mode) {
  switch (mode) {
    case CompensationMode::kPaper:
      return "paper";
    case CompensationMode::kNone:
      return "none";
    case CompensationMode::kReplay:
      return "replay";
  }
  return "unknown";
}

StateEstimator::StateEstimator(const StateEstimatorOptions& options)
    : options_(options), filter_(options.ekf), anchor_slot_(options.first_slot), slot_(options.first_slot) {
  if (options_.history_slots < 1) {
    throw std::invalid_argument("StateEstimatorOptions: history_slots must be >= 1");
  }
  const std::vector<double>& w = options_.actuation_lag_probabilities;
  const double total = std::accumulate(w.begin(), w.end(), 0.0);
  if (!w.empty() && (std::any_of(w.begin(), w.end(), [](double p) { return !(p >= 0.0); }) ||
                     std::abs(total - 1.0) > 1e-9 || w.size() > static_cast<std::size_t>(options_.history_slots))) {
    throw std::invalid_argument(
        "StateEstimatorOptions: actuation_lag_probabilities must be non-negative, sum to 1 and be at most "
        "history_slots long");
  }
  if (options_.compensation == CompensationMode::kReplay) anchor_ = filter_;
  if (fusesOlderMeasurements()) current_prior_ = filter_;
}

bool StateEstimator::fusesOlderMeasurements() const {
  return options_.fuse_older_readings && options_.compensation == CompensationMode::kPaper;
}

namespace {
bool changesTheFilter(UpdateStatus s) {
  return s == UpdateStatus::kFused || s == UpdateStatus::kRangeOnly || s == UpdateStatus::kPositionFix;
}
}  // namespace

UpdateStatus StateEstimator::fuseAtItsSlot(const RangeBearing& z, Slot measured_at) {
  SlotRecord& at = record(measured_at);
  Ekf refiltered = *at.prior;
  for (const RangeBearing& m : at.fused) refiltered.update(m);
  const UpdateStatus status = refiltered.update(z);
  if (!changesTheFilter(status)) return status;  // the filter stays as it is
  at.fused.push_back(z);
  for (Slot t = measured_at; t < slot_; ++t) {
    refiltered.predict(record(t).believed_input, record(t).believed_input_variance);
    std::vector<RangeBearing>* fused_there = &current_fused_;
    if (t + 1 < slot_) {
      SlotRecord& next = record(t + 1);
      next.prior = refiltered;
      fused_there = &next.fused;
    } else {
      current_prior_ = refiltered;
    }
    for (const RangeBearing& m : *fused_there) refiltered.update(m);
  }
  filter_ = refiltered;
  return status;
}

FuseResult StateEstimator::fuseMeasurement(const RangeBearing& z, Slot measured_at, Slot now) {
  FuseResult result;
  if (now != slot_) {
    result.status = FuseStatus::kWrongSlot;
    ++counters_.wrong_slot;
    return result;
  }
  if (measured_at > now) {
    result.status = FuseStatus::kFromFuture;
    ++counters_.from_future;
    return result;
  }
  const bool older_allowed = fusesOlderMeasurements();
  if (older_allowed && fused_slots_.count(measured_at) != 0) {
    result.status = FuseStatus::kAlreadyFused;
    ++counters_.already_fused;
    return result;
  }
  if (!older_allowed && last_fused_ && measured_at <= *last_fused_) {
    result.status = FuseStatus::kNotFresher;
    ++counters_.not_fresher;
    return result;
  }
  // In kReplay the anchor is at max(last fused, oldest recorded) <= measured_at
  // once both checks pass, so it can always be predicted forward to measured_at.
  if (measured_at < oldestRecordedSlot()) {
    result.status = FuseStatus::kTooOld;
    ++counters_.too_old;
    return result;
  }

  result.status = FuseStatus::kApplied;
  switch (options_.compensation) {
    case CompensationMode::kNone:
      result.fused_measurement = z;
      result.update = filter_.update(z);
      break;
    case CompensationMode::kPaper:
      if (older_allowed && last_fused_ && measured_at < *last_fused_) {
        result.fused_measurement = z;
        result.update = fuseAtItsSlot(z, measured_at);
        break;
      }
      result.fused_measurement = compensate(z, measured_at);
      result.update = filter_.update(result.fused_measurement);
      if (older_allowed && changesTheFilter(*result.update)) current_fused_.push_back(result.fused_measurement);
      break;
    case CompensationMode::kReplay:
      result.fused_measurement = z;
      result.update = replay(z, measured_at);
      break;
  }
  last_fused_ = last_fused_ ? std::max(*last_fused_, measured_at) : measured_at;
  if (older_allowed) fused_slots_.insert(measured_at);
  countUpdate(*result.update);
  return result;
}

PlanStatus StateEstimator::commitPlan(Slot k, const ControlSequence& plan) {
  if (k != slot_ || plan.generation_slot != k) {
    ++counters_.wrong_slot;
    return PlanStatus::kWrongSlot;
  }
  const bool valid = isValidControlSequence(plan);
  SlotRecord record = believedRecord(k, plan, valid);
  if (fusesOlderMeasurements()) {
    record.prior = std::move(current_prior_);
    record.fused = std::move(current_fused_);
    current_fused_.clear();
  }
  if (valid) {
    record.plan = plan.inputs;
    last_plan_ = plan;
    ++counters_.plans_committed;
  } else {
    ++counters_.plans_rejected;
  }
  filter_.predict(record.believed_input, record.believed_input_variance);  // finite by construction
  history_.push_back(std::move(record));
  ++slot_;
  if (fusesOlderMeasurements()) current_prior_ = filter_;

  while (history_.size() > static_cast<std::size_t>(options_.history_slots)) {
    if (anchor_ && anchor_slot_ == oldestRecordedSlot()) {
      anchor_->predict(history_.front().believed_input, history_.front().believed_input_variance);
      ++anchor_slot_;
    }
    history_.pop_front();
  }
  fused_slots_.erase(fused_slots_.begin(), fused_slots_.lower_bound(oldestRecordedSlot()));
  return valid ? PlanStatus::kCommitted : PlanStatus::kRejectedInvalid;
}

const StateEstimator::SlotRecord& StateEstimator::record(Slot s) const {
  return history_[static_cast<std::size_t>(s - oldestRecordedSlot())];
}

StateEstimator::SlotRecord& StateEstimator::record(Slot s) {
  return history_[static_cast<std::size_t>(s - oldestRecordedSlot())];
}

StateEstimator::SlotRecord StateEstimator::believedRecord(Slot k, const ControlSequence& plan, bool valid) const {
  SlotRecord r;
  r.believed_input = valid ? plan.inputs.front() : believedInputWithoutPlan(k);
  r.reported_heading = filter_.estimate().theta;
  const std::vector<double>& w = options_.actuation_lag_probabilities;
  if (w.empty()) return r;
  // Candidate j: what the actuator applies holding the plan of slot k - j.
  // Before the history (the run's start) it held none and stood still; a
  // slot whose plan was rejected left the actuator on an older plan, whose
  // element that slot believed applied.
  std::vector<Input> candidates(w.size());
  candidates[0] = r.believed_input;
  for (std::size_t j = 1; j < w.size(); ++j) {
    const Slot s = k - static_cast<Slot>(j);
    if (s < oldestRecordedSlot()) break;
    const SlotRecord& older = record(s);
    if (older.plan.empty()) {
      candidates[j] = older.believed_input;
    } else if (j < older.plan.size()) {
      candidates[j] = older.plan[j];
    }
  }
  const ExpectedInput expected = expectedInput(w, candidates);
  r.believed_input = expected.mean;
  r.believed_input_variance = expected.variance;
  return r;
}

// Mirrors the actuator's safe-stop logic with a zero-delay link: keep applying
// the last committed plan while it covers slot k, then stop.
Input StateEstimator::believedInputWithoutPlan(Slot k) const {
  const Slot index = k - last_plan_.generation_slot;
  if (last_plan_.inputs.empty() || index >= static_cast<Slot>(last_plan_.inputs.size())) {
    return Input{};
  }
  return last_plan_.inputs[static_cast<std::size_t>(index)];
}

RangeBearing StateEstimator::compensate(const RangeBearing& z, Slot measured_at) const {
  if (measured_at == slot_) return z;  // nothing to roll forward
  const SlotRecord& at_measurement = record(measured_at);
  Pose rolled = poseFromRangeBearing(z, at_measurement.reported_heading);
  for (Slot t = measured_at; t < slot_; ++t) {
    const auto i = static_cast<std::size_t>(t - measured_at);
    const Input& u =
        i < at_measurement.plan.size() ? at_measurement.plan[i] : record(t).believed_input;
    rolled = stepUnicycle(rolled, u, options_.ekf.ts_s);
  }
  const RangeBearing reading = beaconRangeBearing(rolled);
  // A negative noisy range (within a few sigma_r of the beacon) inverts to the
  // point mirrored through the beacon. Written back with a positive range, that
  // point's bearing is off by pi from the measured one, and the EKF, which
  // trusts a bearing to sigma_alpha, would fuse an innovation of some 90 sigma.
  // (-r, alpha + pi) is the same point and keeps the bearing on the measured ray.
  if (z.range < 0.0) return RangeBearing{-reading.range, wrapAngle(reading.bearing + kPi)};
  return reading;
}

UpdateStatus StateEstimator::replay(const RangeBearing& z, Slot measured_at) {
  predictOver(&*anchor_, anchor_slot_, measured_at);
  anchor_slot_ = measured_at;
  const UpdateStatus status = anchor_->update(z);
  filter_ = *anchor_;
  predictOver(&filter_, measured_at, slot_);
  return status;
}

void StateEstimator::predictOver(Ekf* filter, Slot from, Slot to) const {
  for (Slot t = from; t < to; ++t) filter->predict(record(t).believed_input, record(t).believed_input_variance);
}

void StateEstimator::countUpdate(UpdateStatus status) {
  switch (status) {
    case UpdateStatus::kFused:
      ++counters_.fused;
      break;
    case UpdateStatus::kRangeOnly:
      ++counters_.range_only;
      break;
    case UpdateStatus::kPositionFix:
      ++counters_.position_fix;
      break;
    case UpdateStatus::kRejectedNonFinite:
      ++counters_.rejected_non_finite;
      break;
    case UpdateStatus::kRejectedOutlier:
      ++counters_.rejected_outlier;
      spdlog::debug("slot {}: measurement outside the EKF's innovation gate, not fused", slot_);
      break;
  }
}

}  // namespace ugv
