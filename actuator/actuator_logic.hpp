// The actuator end of Algorithm 1 ("Controller to actuator").
//
// Control sequences U*_j = {u*_j, ..., u*_{j+N}} arrive over the lossy, delayed
// C-A link. A smart receiver keeps the freshest one (highest generation slot
// j). At slot k the actuator applies the element meant for slot k,
// U*_j[k - j]: the prediction the controller made at slot j for slot k. That
// is how the MPC's horizon bridges delays and dropouts.
//
// When no element covers slot k (no sequence yet, or k - j >= length) the
// buffer is exhausted and the configured policy decides the input:
//   kSafeStop: v = 0, omega = 0 (the default; a stopped unicycle is safe).
//   kHoldLast: the last element of the freshest sequence (zero before any).
// Either way the slot is counted in safeStopSlots().
//
// Packets are validated before the smart receiver sees them: an empty sequence
// or one with a non-finite element or an input beyond the robot's limits is
// rejected with ReceiveStatus::kInvalid,
// counted, and never applied; it cannot displace a valid older sequence.
//
// Usage per slot k: offer() every packet delivered during slot k with now = k,
// then call actuate(k) once.
//
// Value semantics: owns a copy of the freshest sequence; copyable and movable.
// No clock, no I/O.
#pragma once

#include <optional>

#include "common/slot_record.hpp"
#include "common/smart_receiver.hpp"
#include "common/types.hpp"

namespace ugv {

enum class BufferExhaustedPolicy {
  kSafeStop,  ///< apply v = 0, omega = 0
  kHoldLast   ///< repeat the last element of the freshest sequence
};

struct ActuatorOptions {
  /// What to apply when no buffered element covers the current slot.
  BufferExhaustedPolicy on_exhausted = BufferExhaustedPolicy::kSafeStop;
  /// The robot's input bounds; a sequence with an input beyond them is invalid.
  InputLimits limits;
};

/// What the actuator applied at one slot.
struct ActuationResult {
  /// The input handed to the plant this slot.
  Input input;
  /// k - j for the freshest sequence j (its age of information at the
  /// actuator), also when that sequence is exhausted; empty before any.
  std::optional<Slot> sequence_age;
  /// True when no element covered slot k and the policy chose the input.
  bool buffer_exhausted = false;
};

/// The actuator's record of slot k (`sequences_delivered`: sequences in the
/// C->A frame of slot k, before validation).
ActuatorRecord actuatorRecord(Slot k, const ActuationResult& result, int sequences_delivered);

class ActuatorLogic {
 public:
  explicit ActuatorLogic(const ActuatorOptions& options = ActuatorOptions{});

  /// Offers a sequence delivered at slot `now`. Returns kInvalid for an empty
  /// or non-finite sequence or one beyond options.limits, otherwise the smart receiver's verdict (kAccepted,
  /// kDuplicate, kStale, or kFromFuture when generation_slot > now).
  ReceiveStatus offer(ControlSequence sequence, Slot now);

  /// The input to apply during slot k. Call once per slot, with k no earlier
  /// than any `now` passed to offer(); a freshest sequence generated after k
  /// (a caller error) is treated as not yet started: exhausted, zero input.
  ActuationResult actuate(Slot k);

  /// Number of actuate() calls whose buffer was exhausted, under either policy.
  long safeStopSlots() const { return exhausted_slots_; }

  /// Number of sequences rejected as kInvalid.
  long invalidSequences() const { return invalid_sequences_; }

  /// The smart receiver, for its counters and the freshest sequence.
  const SmartReceiver<ControlSequence>& receiver() const { return receiver_; }

 private:
  ActuatorOptions options_;
  SmartReceiver<ControlSequence> receiver_;
  long exhausted_slots_ = 0;
  long invalid_sequences_ = 0;
};

}  // namespace ugv
