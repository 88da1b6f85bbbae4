// ugv_channel: the wireless links of a distributed run, both by default or
// one with --link s2c|c2a (then two channel processes make a run). Each slot
// k a link waits for its producer's packet of slot k, gives it a fate with
// ChannelLink (same link names "s2c"/"c2a" and seed as ugv_sim, so the same
// fates), and publishes the frame of everything due at k, possibly empty.
// Packets are forwarded as received, headers included. In real time a link
// waits for its producer's packet of slot k until its deadline (S->C:
// kSensorWait into the slot, node/slot_clock.hpp; C->A: the slot's end), forwards the frame as soon as the
// packet is in, and otherwise sends the frame at the deadline without it;
// the packet enters the link late, at the slot it arrives in, if at most
// kMaxLateSlots late (a deadline miss of its slot), or never (a network
// drop). Writes
// channel_s2c.csv / channel_c2a.csv. Options and exit statuses:
// node/node.hpp, node_error.hpp; --help.
#include <optional>
#include <vector>
#include <type_traits>
#include <utility>

#include "channel/channel_link.hpp"
#include "node/csv_part.hpp"
#include "node/inbox.hpp"
#include "node/resumed_part.hpp"
#include "node/run_parts.hpp"
#include "node/telemetry_publisher.hpp"

namespace ugv {
namespace {

/// One link: Packet in from `producer`, Frame out to `consumer`, one Part
/// row per slot.
template <typename Packet, typename Frame, typename Part>
class LinkRelay {
 public:
  /// `deadline`: real time, how far into slot k (in Ts) to wait for its packet.
  LinkRelay(Node& node, const LinkOptions& options, const char* link_name, Duty producer, Duty consumer,
            double deadline)
      : node_(node),
        link_name_(link_name),
        consumer_(consumer),
        deadline_(deadline),
        link_(options, node.config().seed, link_name),
        inbox_(node, producer, [&node](auto& packet, Slot, const InnerReport&) { return checkContent(packet, node.limits()); }),
        out_(node.participant(), node.writerOptions()),
        stamper_(node.runId()),
        part_(node),
        telemetry_(node) {}

  ReaderFrom source() const { return inbox_.source(); }
  WriterTo sink() { return {&out_, consumer_}; }

  void relay(Slot k) {
    LinkRecord row;
    row.slot = k;
    row.dropped = row.rejected = true;  // until the packet of slot k enters the link
    for (Packet& packet : inputs(k)) {
      const bool own = packet.header().generation_slot() == k;
      const PacketFate fate = link_.send(std::move(packet), k);
      if (own) row = linkRecord(k, fate);
    }
    using Delayed = typename std::decay_t<decltype(std::declval<Frame&>().packets())>::value_type;
    Frame frame;
    frame.header(stamper_.next(k));
    for (Packet& packet : link_.deliver(k)) {
      Delayed delayed;
      delayed.delay_ms(static_cast<double>(k - packet.header().generation_slot()) * node_.config().ts_s * 1e3);
      delayed.packet(std::move(packet));
      frame.packets().push_back(std::move(delayed));
    }
    if (frame.packets().size() > ugv_msgs::MAX_FRAME_PACKETS) {
      throw std::length_error("more packets due at slot " + std::to_string(k) + " than a frame holds");
    }
    if (part_.publishes(k)) out_.writeOrThrow(frame, "the frame of slot " + std::to_string(k) + " on " + out_.topicName());
    row.delivered = static_cast<int>(frame.packets().size());
    part_.write(k, row);
    if (k >= part_.finished()) telemetry_.publish(LinkTelemetry{consumer_ == Duty::kController, row, {}});
  }

 private:
  /// The packets entering the link at slot k. Lock-step: the producer's
  /// packet of slot k (none if refused). Real time: what arrives by the
  /// deadline, late packets of up to kMaxLateSlots before k included (each a
  /// missed deadline of its own slot); one later than that is as good as
  /// lost on the network. A packet that never arrives is no missed
  /// deadline but a network drop (NetworkTally, in the inbox).
  std::vector<Packet> inputs(Slot k) {
    std::vector<Packet> got;
    if (!node_.realtime()) {
      if (std::optional<Packet> packet = inbox_.await(k).packet) got.push_back(std::move(*packet));
      return got;
    }
    for (Packet& packet : inbox_.collect(k, node_.clock().at(k, deadline_), true)) {
      const Slot slot = packet.header().generation_slot();
      if (slot < k - kMaxLateSlots) {
        node_.figures().countNetworkDropped(hopFrom(inbox_.source().second), 1);
        continue;
      }
      if (slot < k) node_.figures().countMiss(slot, link_name_);
      got.push_back(std::move(packet));
    }
    return got;
  }

  Node& node_;
  const char* link_name_;
  Duty consumer_;
  double deadline_;
  ChannelLink<Packet> link_;
  Inbox<Packet> inbox_;
  Writer<Frame> out_;
  PacketStamper stamper_;
  ResumedPart<Part> part_;
  TelemetryPublisher<ugv_msgs::LinkTelemetry> telemetry_;
};

using S2cRelay = LinkRelay<ugv_msgs::SensorPacket, ugv_msgs::SensorFrame, S2cPart>;
using C2aRelay = LinkRelay<ugv_msgs::ControlPacket, ugv_msgs::ControlFrame, C2aPart>;

void runChannel(Node& node, const std::string& link) {
  const ScenarioConfig& c = node.config();
  std::optional<S2cRelay> s2c;
  std::optional<C2aRelay> c2a;
  std::vector<WriterTo> writers;
  std::vector<ReaderFrom> readers;
  if (link != "c2a") {
    s2c.emplace(node, c.sensor_to_controller, "s2c", Duty::kSensor, Duty::kController, kSensorWait);
    writers.push_back(s2c->sink());
    readers.push_back(s2c->source());
  }
  if (link != "s2c") {
    c2a.emplace(node, c.controller_to_actuator, "c2a", Duty::kController, Duty::kActuator, 1.0);
    writers.push_back(c2a->sink());
    readers.push_back(c2a->source());
  }
  node.start(writers, readers);
  node.runSlots(writers, [&](Slot k) {
    if (s2c) s2c->relay(k);  // the ring's order: S->C at k, then C->A at k
    if (c2a) c2a->relay(k);
  });
}

}  // namespace
}  // namespace ugv

int main(int argc, char** argv) {
  std::string link;
  return ugv::nodeMain(
      argc, argv,
      {"Channel emulator of a distributed UGV run: the S->C and C->A links",
       [&link](CLI::App& app) {
         app.add_option("--link", link, "Serve only this link (default: both)")->check(CLI::IsMember({"s2c", "c2a"}));
       },
       [&link] { return *ugv::knownRole(link.empty() ? "channel" : "channel-" + link); },
       [&link](ugv::Node& node) { ugv::runChannel(node, link); }});
}
