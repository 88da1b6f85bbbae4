// One emulated link as both ugv_sim and the ugv_channel process run it: each
// packet sent at slot k gets a fate from the LinkEmulator (dropped, or delayed
// by d slots) and, if it survives, is delivered at slot k + d.
//
// Payload is any movable type. Owns its emulator and queued payloads;
// copyable if Payload is.
#pragma once

#include <string_view>
#include <vector>

#include "channel/delay_line.hpp"
#include "channel/link_emulator.hpp"
#include "common/slot_record.hpp"

namespace ugv {

/// A link's record of slot k, with the fate of the packet sent at k.
inline LinkRecord linkRecord(Slot k, const PacketFate& fate) {
  LinkRecord r;
  r.slot = k;
  r.dropped = fate.dropped;
  r.delay = fate.delay_slots;
  return r;
}

template <typename Payload>
class ChannelLink {
 public:
  ChannelLink(const LinkOptions& options, std::uint64_t run_seed, std::string_view link_name)
      : emulator_(options, run_seed, link_name) {}

  /// Sends `payload` at slot `now`; returns its fate.
  PacketFate send(Payload payload, Slot now) {
    const PacketFate fate = emulator_.transmit();
    if (!fate.dropped) queue_.push(std::move(payload), now + fate.delay_slots);
    return fate;
  }

  /// Everything due at or before `now`, in due order.
  std::vector<Payload> deliver(Slot now) { return queue_.popDue(now); }

  const LinkEmulator& emulator() const { return emulator_; }

 private:
  LinkEmulator emulator_;
  DelayLine<Payload> queue_;
};

}  // namespace ugv
