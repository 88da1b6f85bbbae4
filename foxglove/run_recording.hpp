// run.mcap: a run's recording for Foxglove, on the channels of the live
// server (foxglove/channels.hpp), each message logged at its slot's time.
// Written as the run goes (chunks of about 1 MiB); complete, with its
// summary and index, once finish() or the destructor has run.
#pragma once

#include <string>
#include <vector>

#include "foxglove/encode.hpp"
#include "foxglove/mcap_writer.hpp"

namespace ugv {

class RunRecording {
 public:
  static constexpr const char* kFile = "run.mcap";

  /// Opens <directory>/run.mcap and declares every channel; throws
  /// std::runtime_error naming the file if it cannot. `ts_s`: slot length.
  RunRecording(const std::string& directory, double ts_s);

  /// Appends the messages of one role's slot (foxglove/encode.hpp).
  template <typename Telemetry>
  void add(const Telemetry& telemetry) {
    messages_.clear();
    encodeTelemetry(telemetry, ts_s_, messages_);
    for (const FoxgloveMessage& m : messages_) {
      writer_.write(channel_ids_[static_cast<std::size_t>(m.channel)], static_cast<std::uint64_t>(m.log_time_ns), m.data);
    }
  }
  void finish() { writer_.finish(); }

  std::uint64_t bytesWritten() const { return writer_.bytesWritten(); }
  std::uint64_t messageCount() const { return writer_.messageCount(); }

 private:
  double ts_s_;
  McapWriter writer_;
  std::vector<std::uint16_t> channel_ids_;  ///< by FoxgloveChannel
  std::vector<FoxgloveMessage> messages_;
};

}  // namespace ugv
