// Where a baseline's pose comes from: its own raw localisation (RawLocalizer,
// what the paper's baselines have), or, as an ablation, the paper's
// compensator + EKF (StateEstimator), so that a comparison can tell how much
// of a method's error is its control law and how much its localisation.
//
// Timing per slot k, as for both wrapped classes: fuse() if a fresh reading
// arrived, read pose(), then commit(k, sent) with the sequence sent at k.
//
// Value semantics: owns the one it wraps; copyable.
#pragma once

#include <optional>

#include "common/types.hpp"
#include "controller/estimation/raw_localizer.hpp"
#include "controller/estimation/state_estimator.hpp"

namespace ugv {

class BaselineLocalizer {
 public:
  /// The EKF when `ekf` is given, else the raw localiser of `raw`.
  BaselineLocalizer(const RawLocalizerOptions& raw, const std::optional<StateEstimatorOptions>& ekf);

  /// True when the reading was taken (kApplied of either class).
  bool fuse(const RangeBearing& z, Slot measured_at, Slot now);
  /// The pose at the current slot.
  const Pose& pose() const;
  /// Records the sequence sent at slot k (its first input is believed applied).
  void commit(Slot k, const ControlSequence& sent);

  bool usesEkf() const { return ekf_.has_value(); }

 private:
  std::optional<RawLocalizer> raw_;
  std::optional<StateEstimator> ekf_;
};

}  // namespace ugv
