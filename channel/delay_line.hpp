// Holds packets in flight until their due slot.
//
// The paper's delivery rule: a packet sent at slot k with delay d is
// delivered at slot k + d. The sender calls push(payload, k + d) with d from
// LinkEmulator::transmit(); the receiver calls popDue(now) once per slot and
// gets everything due by then.
//
// Release order is (due slot, push order): earlier due slots first, and
// payloads due in the same slot in the order they were pushed. The order is
// thus a pure function of the calls, never of addresses or hashing, so runs
// are reproducible. Nothing is released before its due slot; a payload whose
// due slot has already passed is released at the next popDue.
//
// Payload is any movable type. A DelayLine owns its pending payloads; it is
// copyable (if Payload is) and movable, and a copy is independent.
#pragma once

#include <cstddef>
#include <map>
#include <utility>
#include <vector>

#include "common/types.hpp"

namespace ugv {

template <typename Payload>
class DelayLine {
 public:
  /// Queues `payload` for delivery at `due_slot`.
  void push(Payload payload, Slot due_slot) {
    // multimap inserts at the upper end of an equal range, which keeps
    // push order among payloads with the same due slot.
    pending_.emplace(due_slot, std::move(payload));
  }

  /// Removes and returns every payload with due slot <= now, in release order.
  std::vector<Payload> popDue(Slot now) {
    std::vector<Payload> due;
    const auto end = pending_.upper_bound(now);
    for (auto it = pending_.begin(); it != end; ++it) {
      due.push_back(std::move(it->second));
    }
    pending_.erase(pending_.begin(), end);
    return due;
  }

  /// Number of payloads not yet released.
  std::size_t pending() const { return pending_.size(); }

 private:
  std::multimap<Slot, Payload> pending_;
};

}  // namespace ugv
