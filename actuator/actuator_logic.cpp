#include "actuator/actuator_logic.hpp"

#include <utility>

#include "common/validity.hpp"

namespace ugv {

ActuatorLogic::ActuatorLogic(const ActuatorOptions& options) : options_(options) {}

ReceiveStatus ActuatorLogic::offer(ControlSequence sequence, Slot now) {
  if (!isValidControlSequence(sequence, options_.limits)) {
    ++invalid_sequences_;
    return ReceiveStatus::kInvalid;
  }
  return receiver_.offer(std::move(sequence), now);
}

ActuationResult ActuatorLogic::actuate(Slot k) {
  ActuationResult result;
  const ControlSequence* freshest = receiver_.freshest();
  if (freshest != nullptr && k >= freshest->generation_slot) {
    const Slot index = k - freshest->generation_slot;
    result.sequence_age = index;
    if (index < static_cast<Slot>(freshest->inputs.size())) {
      result.input = freshest->inputs[static_cast<std::size_t>(index)];
      return result;
    }
    if (options_.on_exhausted == BufferExhaustedPolicy::kHoldLast) {
      result.input = freshest->inputs.back();  // non-empty: validated in offer()
    }
  }
  result.buffer_exhausted = true;  // result.input is zero unless held above
  ++exhausted_slots_;
  return result;
}

ActuatorRecord actuatorRecord(Slot k, const ActuationResult& result, int sequences_delivered) {
  ActuatorRecord r;
  r.slot = k;
  r.applied = result.input;
  r.control_age = result.sequence_age;
  r.buffer_exhausted = result.buffer_exhausted;
  r.sequences_delivered = sequences_delivered;
  return r;
}

}  // namespace ugv
