// What the real network did to one producer's packets on one DDS hop, told
// apart from what the channel emulator did. Every producer numbers its
// packets 0, 1, 2, ... (PacketStamper), so a gap in the sequence numbers of
// the packets that arrive is packets the network lost (real time uses
// best-effort topics: nothing is repaired). Plain value, no DDS.
#pragma once

#include <cstdint>
#include <optional>

namespace ugv {

class NetworkTally {
 public:
  /// A packet of the producer with header sequence number `sequence`
  /// arrived (numbers only rise: the receiver refuses replays before). Returns
  /// how many packets the network lost just before it.
  long arrived(std::uint32_t sequence) {
    const long lost = last_ && sequence > *last_ ? static_cast<long>(sequence - *last_ - 1) : 0;
    last_ = sequence;
    dropped_ += lost;
    return lost;
  }
  /// The producer is a new participant (a restart): numbering starts afresh.
  void restart() { last_.reset(); }
  /// Packets lost so far.
  long dropped() const { return dropped_; }

 private:
  std::optional<std::uint32_t> last_;
  long dropped_ = 0;
};

}  // namespace ugv
