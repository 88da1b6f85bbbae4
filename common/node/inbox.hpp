// The receiving end of one topic in the lock-step ring: a Reader<T>, the
// header checks of its producer (PacketGate) and a content check. await(k)
// returns the producer's packet for slot k; every other packet is refused,
// counted and logged (RejectionLog), never handed out.
//
// T is one of the packets of idl/ugv_packets.idl. Not copyable.
#pragma once

#include <chrono>
#include <deque>
#include <functional>
#include <optional>
#include <string>

#include "common/node/node.hpp"

namespace ugv {

/// The producer's input for one slot.
template <typename T>
struct SlotInput {
  Slot slot = 0;
  /// Empty when the producer's packet for the slot failed its content check:
  /// the slot goes on as if nothing had arrived.
  std::optional<T> packet;
};

template <typename T>
class Inbox {
 public:
  /// Refuses the packet as a whole (a Finding) or accepts it, possibly after
  /// removing bad inner packets, each passed to the InnerReport.
  using ContentCheck = std::function<std::optional<Finding>(T& packet, Slot k, const InnerReport& report)>;

  Inbox(Node& node, Duty producer, ContentCheck check)
      : node_(node), producer_(producer), check_(std::move(check)), reader_(node.participant()),
        gate_(node.runId()) {}

  /// For Node::start: the reader and the duty that writes to it.
  ReaderFrom source() const { return {&reader_, producer_}; }

  /// Waits for the producer's packet for slot k, calling node.pulse()
  /// between waits (which throws NodeAbort on a stop signal or a lost peer).
  SlotInput<T> await(Slot k) {
    for (;;) {
      while (!pending_.empty()) {
        Received<T> received = std::move(pending_.front());
        pending_.pop_front();
        if (std::optional<SlotInput<T>> input = admit(std::move(received), k)) return std::move(*input);
      }
      node_.pulse();
      if (reader_.waitForData(std::chrono::milliseconds(50))) {
        for (Received<T>& received : reader_.takeAllWithSenders()) pending_.push_back(std::move(received));
      }
    }
  }

 private:
  std::optional<SlotInput<T>> admit(Received<T> received, Slot k) {
    const InnerReport report = [this](const Finding& finding) { node_.rejections().reject(reader_.topicName(), finding); };
    const bool from_producer = node_.peers().isFrom(producer_, received.sender);
    if (std::optional<Finding> finding = gate_.check(received.sample.header(), from_producer, k)) {
      report(*finding);
      return std::nullopt;
    }
    SlotInput<T> input{k, std::move(received.sample)};
    if (std::optional<Finding> finding = check_(*input.packet, k, report)) {
      report(*finding);
      input.packet.reset();
    }
    return input;
  }

  Node& node_;
  Duty producer_;
  ContentCheck check_;
  Reader<T> reader_;
  PacketGate gate_;
  std::deque<Received<T>> pending_;
};

}  // namespace ugv
