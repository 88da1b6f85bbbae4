#include "common/dds/packet_header.hpp"

#include <chrono>

#include "common/random_streams.hpp"

namespace ugv {

std::uint64_t runId(std::string_view scenario_text, std::uint64_t seed) {
  return mixSeed(hashPurpose(scenario_text) ^ mixSeed(seed));
}

std::int64_t systemClockNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

ugv_msgs::PacketHeader PacketStamper::next(Slot generation_slot) {
  ugv_msgs::PacketHeader header;
  header.generation_slot(generation_slot);
  header.sender_stamp_ns(systemClockNs());
  header.run_id(run_id_);
  header.sequence_number(next_sequence_++);
  return header;
}

HeaderVerdict HeaderValidator::check(const ugv_msgs::PacketHeader& header) {
  if (!sameRun(header)) return HeaderVerdict::kWrongRun;
  if (last_sequence_ && header.sequence_number() <= *last_sequence_) {
    return HeaderVerdict::kReplay;
  }
  last_sequence_ = header.sequence_number();
  return HeaderVerdict::kOk;
}

}  // namespace ugv
