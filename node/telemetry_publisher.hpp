// One process's telemetry topic (idl/ugv_telemetry.idl): what viewers
// (ugv_monitor --foxglove) show of its slots, beside the control path.
// Best effort, keep last, never read by a role and never waited for (the
// process's start-up and finish ignore it), so a run is the same with it on
// or off; foxglove.telemetry: false creates no writer at all.
//
// publish() fills in the process's deadline misses so far (0 in lock-step,
// which has none) and never throws: a sample that cannot be converted or
// queued is dropped, counted (counter telemetry_dropped) and warned about
// once, because telemetry must never stop a run.
#pragma once

#include <spdlog/spdlog.h>

#include <optional>
#include <stdexcept>

#include "common/dds/packet_header.hpp"
#include "common/dds/telemetry_converters.hpp"
#include "node/node.hpp"

namespace ugv {

template <typename Msg>
class TelemetryPublisher {
 public:
  explicit TelemetryPublisher(Node& node) : node_(node), stamper_(node.runId()) {
    if (!node.config().foxglove.telemetry) return;
    WriterOptions options;
    options.delivery = Delivery::kLatestOnly;
    options.max_samples = kDepth;
    writer_.emplace(node.participant(), options);
  }

  template <typename Telemetry>
  void publish(Telemetry telemetry) {
    if (!writer_) return;
    const Slot k = telemetry.record.slot;
    // Lock-step keeps no deadlines: no count, not a count of 0.
    if (node_.realtime()) telemetry.deadline_misses = node_.figures().missedSlots(node_.firstSlot(), k + 1);
    bool sent = false;
    try {
      sent = writer_->write(toMsg(telemetry, stamper_.next(k), node_.config().ts_s));
    } catch (const std::exception& e) {
      if (dropped_ == 0) spdlog::warn("{}: slot {} not published: {}", writer_->topicName(), k, e.what());
    }
    if (sent) return;
    if (dropped_++ == 0) spdlog::warn("{}: a sample could not be published (counted in telemetry_dropped)", writer_->topicName());
    node_.setCounter("telemetry_dropped", dropped_);
  }

 private:
  /// Samples kept by the writer: best effort resends none, so a few suffice.
  static constexpr std::int32_t kDepth = 8;
  Node& node_;
  std::optional<Writer<Msg>> writer_;
  PacketStamper stamper_;
  long dropped_ = 0;
};

}  // namespace ugv
