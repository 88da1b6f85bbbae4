#include "controller/estimation/raw_localizer.hpp"

#include <stdexcept>

#include "common/unicycle.hpp"
#include "common/beacon_model.hpp"

namespace ugv {

RawLocalizer::RawLocalizer(const RawLocalizerOptions& options)
    : options_(options), pose_(options.initial_pose) {
  if (!(options_.ts_s > 0.0)) throw std::invalid_argument("RawLocalizerOptions: ts_s must be > 0");
  if (options_.history_slots < 1) {
    throw std::invalid_argument("RawLocalizerOptions: history_slots must be >= 1");
  }
}

LocalizeStatus RawLocalizer::fuse(const RangeBearing& z, Slot measured_at, Slot now) {
  if (now != slot_) return LocalizeStatus::kWrongSlot;
  if (measured_at > now) return LocalizeStatus::kFromFuture;
  if (options_.stale == StaleHandling::kAsCurrent) {
    pose_ = poseFromRangeBearing(z, pose_.theta);
    return LocalizeStatus::kApplied;
  }
  const Slot age = now - measured_at;
  if (age > static_cast<Slot>(history_.size())) return LocalizeStatus::kTooOld;
  const auto first = history_.end() - static_cast<std::ptrdiff_t>(age);
  Pose rolled = poseFromRangeBearing(z, age == 0 ? pose_.theta : first->heading);
  for (auto it = first; it != history_.end(); ++it) rolled = stepUnicycle(rolled, it->command, options_.ts_s);
  pose_ = rolled;
  return LocalizeStatus::kApplied;
}

LocalizeStatus RawLocalizer::commit(Slot k, const Input& commanded) {
  if (k != slot_) return LocalizeStatus::kWrongSlot;
  if (options_.stale == StaleHandling::kAsCurrent) {
    pose_.theta += options_.ts_s * commanded.omega;
  } else {
    history_.push_back(SlotRecord{pose_.theta, commanded});
    if (history_.size() > static_cast<std::size_t>(options_.history_slots)) history_.pop_front();
    pose_ = stepUnicycle(pose_, commanded, options_.ts_s);
  }
  ++slot_;
  return LocalizeStatus::kApplied;
}

}  // namespace ugv
