// Filling and checking the PacketHeader every packet carries.
//
// Sender side: one PacketStamper per writer numbers its packets 0, 1, 2, ...
// and stamps the run id and the sender's clock.
// Receiver side: one HeaderValidator per sender rejects packets of another
// run and replays (a sequence number not above the last one accepted).
//
// Sequence numbers are per DDS hop: the channel emulator forwards packets
// inside its frames with their original headers, possibly reordered by the
// emulated delays. Validate a frame's own header with a HeaderValidator and
// the packets inside it only with sameRun(); duplicates and stale packets
// inside frames are the SmartReceiver's business (common/smart_receiver.hpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include <ugv_packets.h>

#include "common/types.hpp"

namespace ugv {

/// The run id all processes of one run share: a hash of the scenario file's
/// text and the seed. Stable across platforms and builds.
std::uint64_t runId(std::string_view scenario_text, std::uint64_t seed);

/// Nanoseconds since the Unix epoch on the system clock: the value of
/// PacketHeader::sender_stamp_ns (informational only) and of
/// PeerStatus::start_epoch_ns.
std::int64_t systemClockNs();

/// Makes the headers of one sender's packets.
class PacketStamper {
 public:
  explicit PacketStamper(std::uint64_t run_id) : run_id_(run_id) {}

  /// Header for the next packet, generated for `generation_slot`; takes the
  /// next sequence number and stamps systemClockNs().
  ugv_msgs::PacketHeader next(Slot generation_slot);

  std::uint64_t runId() const { return run_id_; }

 private:
  std::uint64_t run_id_;
  std::uint32_t next_sequence_ = 0;
};

/// Verdict on a received header.
enum class HeaderVerdict {
  kOk,        ///< same run, sequence number above every one accepted before
  kWrongRun,  ///< run id differs: a packet of another run
  kReplay     ///< sequence number not above the last accepted one
};

/// Checks the headers of one sender, in arrival order.
class HeaderValidator {
 public:
  explicit HeaderValidator(std::uint64_t run_id) : run_id_(run_id) {}

  /// Verdict on `header`; a kOk header's sequence number is remembered.
  HeaderVerdict check(const ugv_msgs::PacketHeader& header);

  bool sameRun(const ugv_msgs::PacketHeader& header) const {
    return header.run_id() == run_id_;
  }

 private:
  std::uint64_t run_id_;
  std::optional<std::uint32_t> last_sequence_;
};

}  // namespace ugv
