// The receiving end of one topic of the ring: a Reader<T>, the header checks
// of its producer (PacketGate) and a content check. Lock-step: await(k)
// returns the producer's packet for slot k (reliable topic). Real time:
// collect(k, deadline) returns what arrives before a wall-clock deadline
// (best-effort topic), and counts what the network did on the hop: packets
// lost (gaps in the sequence numbers, NetworkTally) and packets sent in time
// for their slot's point yet arriving after it (late). Every other packet is
// refused, counted and logged (RejectionLog), never handed out. When the
// producer's duty is bound to a new participant (a restarted peer), the
// sequence-number check starts afresh for it.
//
// Lock-step rejoin (docs/distributed.md, "Restarts"): every input await()
// hands out is first recorded in the topic's journal (node/input_journal.hpp),
// and a restarted incarnation's await(k) returns its earlier incarnations'
// record of slot k while there is one (a replayed slot, Node::noteReplayed).
// A restarted producer publishes again from the last slot its earlier
// incarnation finished, and a producer re-sends its last packet to a
// restarted consumer, so after a restart on either side the first packets
// may be for slots this inbox already has: until the one of the slot
// expected arrives, such packets from the bound producer are re-sends,
// dropped and counted (counter resent_<topic>), not refused.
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

#include <spdlog/spdlog.h>

#include "node/input_journal.hpp"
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
        reader_(node.participant(), node.readerOptions()), gate_(node.runId()),
        name_(reader_.topicName().substr(reader_.topicName().rfind('/') + 1)),
        catching_up_(node.rejoining()) {
    if (!node.realtime()) journal_.emplace(node.outDir(), name_ + ".journal", node.incarnation());
  }

  /// For Node::start: the reader and the duty that writes to it.
  ReaderFrom source() const { return {&reader_, producer_}; }

  /// Lock-step: waits for the producer's packet for slot k, calling
  /// node.pulse() between waits (which throws NodeAbort on a stop signal or
  /// a lost peer).
  SlotInput<T> await(Slot k) {
    if (const JournalRecord* record = journal_ ? journal_->recorded(k) : nullptr) {
      node_.noteReplayed(k);
      return replayed(k, *record);
    }
    for (;;) {
      while (!pending_.empty()) {
        Received<T> received = std::move(pending_.front());
        pending_.pop_front();
        if (std::optional<SlotInput<T>> input = admit(std::move(received), k)) {
          if (journal_) journal_->append(k, input->packet ? JournalRecord(toCdr(*input->packet)) : std::nullopt);
          return std::move(*input);
        }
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

  SlotInput<T> replayed(Slot k, const JournalRecord& record) const {
    if (!record) return SlotInput<T>{k, std::nullopt};
    std::optional<T> packet = fromCdr<T>(*record);
    if (!packet) throw std::runtime_error(name_ + ".journal: the record of slot " + std::to_string(k) + " does not parse");
    return SlotInput<T>{k, std::move(packet)};
  }

  std::optional<SlotInput<T>> admit(Received<T> received, Slot k) {
    const InnerReport report = [this](const Finding& finding) { node_.rejections().reject(reader_.topicName(), finding); };
    if (const SenderId* producer = node_.peers().participantOf(producer_)) {
      if (!gate_sender_ || !gate_sender_->sameParticipant(*producer)) {
        // A producer bound anew after the first is a restarted one.
        catching_up_ = catching_up_ || (gate_sender_.has_value() && !node_.realtime());
        gate_ = PacketGate(node_.runId());
        gate_sender_ = *producer;
        network_.restart();
      }
    }
    const bool from_producer = node_.peers().isFrom(producer_, received.sender);
    const ugv_msgs::PacketHeader& header = received.sample.header();
    if (catching_up_ && from_producer && header.run_id() == node_.runId() && header.generation_slot() < k) {
      node_.setCounter("resent_" + name_, ++resent_);
      spdlog::debug("dropped a re-sent {} of slot {} while at slot {}", name_, header.generation_slot(), k);
      return std::nullopt;
    }
    if (std::optional<Finding> finding = gate_.check(received.sample.header(), from_producer, k)) {
      report(*finding);
      return std::nullopt;
    }
    if (const long lost = network_.arrived(received.sample.header().sequence_number())) {
      node_.figures().countNetworkDropped(hopFrom(producer_), lost);
    }
    catching_up_ = false;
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
  std::string name_;                     ///< the topic's last component, "sensor_frames"
  std::optional<InputJournal> journal_;  ///< lock-step only
  bool catching_up_;                     ///< earlier slots from the producer are re-sends
  long resent_ = 0;
};

}  // namespace ugv
