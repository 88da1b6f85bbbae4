// The receiving end of one topic of the ring: a Reader<T>, the header checks
// of its producer (PacketGate) and a content check. Lock-step: await(k)
// returns the producer's packet for slot k (reliable topic). Real time:
// collect(k, deadline) returns what arrives before a wall-clock deadline
// (best-effort topic), and counts what the network did on the hop: packets
// lost (gaps in the sequence numbers, NetworkTally) and packets sent in time
// for their slot's point yet arriving after it (late). Every other packet is
// refused, counted and logged (RejectionLog), never handed out. When the
// producer's duty is bound to a new participant (a restarted peer, real
// time), the sequence-number check starts afresh for it.
//
// T is one of the packets of idl/ugv_packets.idl. Not copyable.
#pragma once

#include <chrono>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "node/network_tally.hpp"
#include "node/node.hpp"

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
      : node_(node), producer_(producer), check_(std::move(check)),
        reader_(node.participant(), node.readerOptions()), gate_(node.runId()) {}

  /// For Node::start: the reader and the duty that writes to it.
  ReaderFrom source() const { return {&reader_, producer_}; }

  /// Lock-step: waits for the producer's packet for slot k, calling
  /// node.pulse() between waits (which throws NodeAbort on a stop signal or
  /// a lost peer).
  SlotInput<T> await(Slot k) {
    for (;;) {
      while (!pending_.empty()) {
        Received<T> received = std::move(pending_.front());
        pending_.pop_front();
        if (std::optional<SlotInput<T>> input = admit(std::move(received), k)) return std::move(*input);
      }
      take(std::chrono::milliseconds(50));
    }
  }

  /// Real time: the valid packets for slots up to k that arrive before
  /// `deadline_ns` (system clock; the receiver's point in slot k), in
  /// arrival order; returns at once when the one for slot k is in if
  /// `until_k`. Packets for later slots wait for a later call. Each accepted
  /// packet's hop latency goes to the node's figures, and so does a packet
  /// for an earlier slot (late: it missed its own slot's point), and among
  /// those one that was sent before that point (network late).
  std::vector<T> collect(Slot k, std::int64_t deadline_ns, bool until_k) {
    std::vector<T> out;
    const std::string hop = hopFrom(producer_);
    for (;;) {
      while (!pending_.empty() && pending_.front().sample.header().generation_slot() <= k) {
        Received<T> received = std::move(pending_.front());
        pending_.pop_front();
        const Slot slot = received.sample.header().generation_slot();
        const std::int64_t sent_ns = received.sample.header().sender_stamp_ns();
        const std::int64_t arrived_ns = received.received_ns;
        std::optional<SlotInput<T>> input = admit(std::move(received), slot);
        if (!input || !input->packet) continue;
        node_.figures().addLatency(hop, sent_ns, arrived_ns);
        const std::int64_t slot_point_ns = deadline_ns - (node_.clock().at(k) - node_.clock().at(slot));
        if (slot < k) node_.figures().countLate(hop);
        if (slot < k && sent_ns <= slot_point_ns && arrived_ns > slot_point_ns) node_.figures().countNetworkLate(hop);
        out.push_back(std::move(*input->packet));
        if (until_k && slot == k) return out;
      }
      // Waits to the nanosecond: a wait rounded to whole milliseconds, with
      // the rest slept blind, held a packet arriving in the last fraction of
      // a millisecond until the deadline (with 2 ms one-way delay, one S->C
      // frame in seven reached the controller after its point).
      const std::chrono::nanoseconds left(deadline_ns - systemClockNs());
      if (left.count() <= 0) return out;
      take(std::min<std::chrono::nanoseconds>(std::chrono::milliseconds(50), left));
    }
  }

 private:
  /// Calls node.pulse(), then waits up to `timeout` for packets.
  void take(std::chrono::nanoseconds timeout) {
    node_.pulse();
    if (reader_.waitForData(timeout)) {
      for (Received<T>& received : reader_.takeAllWithSenders()) pending_.push_back(std::move(received));
    }
  }

  std::optional<SlotInput<T>> admit(Received<T> received, Slot k) {
    const InnerReport report = [this](const Finding& finding) { node_.rejections().reject(reader_.topicName(), finding); };
    if (const SenderId* producer = node_.peers().participantOf(producer_)) {
      if (!gate_sender_ || !gate_sender_->sameParticipant(*producer)) {
        gate_ = PacketGate(node_.runId());
        gate_sender_ = *producer;
        network_.restart();
      }
    }
    const bool from_producer = node_.peers().isFrom(producer_, received.sender);
    if (std::optional<Finding> finding = gate_.check(received.sample.header(), from_producer, k)) {
      report(*finding);
      return std::nullopt;
    }
    if (const long lost = network_.arrived(received.sample.header().sequence_number())) {
      node_.figures().countNetworkDropped(hopFrom(producer_), lost);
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
  std::optional<SenderId> gate_sender_;  ///< the participant gate_ checks sequence numbers of
  NetworkTally network_;                 ///< of gate_sender_'s packets
  std::deque<Received<T>> pending_;
};

}  // namespace ugv
