// The smart receiver of Algorithm 1, used at both ends of the loop: at the
// controller over sensor readings, at the actuator over control sequences.
//
// It keeps the freshest packet delivered so far, i.e. the one with the highest
// generation slot. Age of information at slot k is k - generation_slot of that
// packet, so when nothing fresher arrives the age grows by one per slot (the
// intent of Algorithm 1, whose inequality is garbled in print). A duplicate or
// older packet never replaces a fresher one; it is counted and dropped.
//
// Packet is any type with a public `Slot generation_slot` member. The receiver
// owns a copy of the freshest packet; it is copyable and movable.
#pragma once

#include <optional>
#include <utility>

#include "common/types.hpp"

namespace ugv {

/// What happened to an offered packet.
enum class ReceiveStatus {
  kAccepted,    ///< fresher than anything held; now the freshest
  kDuplicate,   ///< same generation slot as the freshest; ignored
  kStale,       ///< older than the freshest; ignored
  kFromFuture,  ///< generated after the current slot; rejected as invalid
  kInvalid      ///< malformed content (e.g. empty or non-finite); rejected.
                ///< Never returned by SmartReceiver itself: wrappers that
                ///< validate packet content first (ActuatorLogic) return it.
};

template <typename Packet>
class SmartReceiver {
 public:
  /// Offers a packet delivered at slot `now`. Returns what was done with it.
  ReceiveStatus offer(Packet packet, Slot now) {
    if (packet.generation_slot > now) {
      ++rejected_future_;
      return ReceiveStatus::kFromFuture;
    }
    if (freshest_) {
      if (packet.generation_slot == freshest_->generation_slot) {
        ++duplicates_;
        return ReceiveStatus::kDuplicate;
      }
      if (packet.generation_slot < freshest_->generation_slot) {
        ++stale_;
        return ReceiveStatus::kStale;
      }
    }
    freshest_ = std::move(packet);
    ++accepted_;
    return ReceiveStatus::kAccepted;
  }

  /// The freshest packet so far, or nullptr before the first one.
  const Packet* freshest() const { return freshest_ ? &*freshest_ : nullptr; }

  /// Age of information at slot `now`; empty before the first packet.
  std::optional<Slot> ageOfInformation(Slot now) const {
    if (!freshest_) return std::nullopt;
    return now - freshest_->generation_slot;
  }

  long accepted() const { return accepted_; }
  long duplicates() const { return duplicates_; }
  long stale() const { return stale_; }
  long rejectedFromFuture() const { return rejected_future_; }

 private:
  std::optional<Packet> freshest_;
  long accepted_ = 0;
  long duplicates_ = 0;
  long stale_ = 0;
  long rejected_future_ = 0;
};

}  // namespace ugv
