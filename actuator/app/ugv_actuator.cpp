// ugv_actuator: the actuator end of a distributed run. Each slot k it waits
// for the channel's ControlFrame of slot k, offers every sequence in it to
// ActuatorLogic (as ugv_sim), actuates and publishes the AppliedInputPacket of
// slot k to the plant. In real time it actuates as soon as the channel's
// frame of slot k is in (the channel sends one per slot, so nothing fresher
// can come for k), or at the actuation point of slot k (0.9 Ts) if it has not
// come by then; frames arriving later count for k + 1, which shows as C->A
// age. Publishing on arrival leaves the hop to the plant the rest of the
// slot, not only its last 0.1 Ts. An input published after the slot's end is
// a deadline miss. Once a role is contested (real time) it
// stops safely for the rest of the run. Writes actuator.csv. Options and exit
// statuses: node/node.hpp, node_error.hpp; --help.
#include "actuator/actuator_logic.hpp"
#include "common/dds/converters.hpp"
#include "node/csv_part.hpp"
#include "node/inbox.hpp"
#include "node/resumed_part.hpp"
#include "node/run_parts.hpp"
#include "node/telemetry_publisher.hpp"

namespace ugv {
namespace {

ugv_msgs::AppliedInputPacket appliedPacket(const ActuationResult& result, const ugv_msgs::PacketHeader& header) {
  ugv_msgs::AppliedInputPacket packet;
  packet.header(header);
  packet.v(result.input.v);
  packet.omega(result.input.omega);
  packet.sequence_age(result.sequence_age ? static_cast<std::int32_t>(*result.sequence_age) : -1);
  packet.buffer_exhausted(result.buffer_exhausted);
  return packet;
}

/// The safe stop of a slot with a contested role: v = omega = 0, counted as
/// a slot without a usable sequence (safe_stop_slots).
ActuationResult contestedStop() {
  ActuationResult stop;
  stop.buffer_exhausted = true;
  return stop;
}

using FrameInbox = Inbox<ugv_msgs::ControlFrame>;

/// The frames to use at slot k: lock-step the one of slot k; real time every
/// frame in until the one of slot k, or until the actuation point.
std::vector<ugv_msgs::ControlFrame> framesAt(Node& node, FrameInbox& frames, Slot k) {
  if (node.realtime()) return frames.collect(k, node.clock().at(k, kActuationPoint), true);
  std::vector<ugv_msgs::ControlFrame> out;
  if (std::optional<ugv_msgs::ControlFrame> frame = frames.await(k).packet) out.push_back(std::move(*frame));
  return out;
}

void runActuator(Node& node) {
  const ScenarioConfig& c = node.config();
  ActuatorLogic actuator(c.actuator);
  Writer<ugv_msgs::AppliedInputPacket> out(node.participant(), node.writerOptions());
  PacketStamper stamper(node.runId());
  FrameInbox frames(node, Duty::kC2aLink, [&node](auto& frame, Slot k, const InnerReport& report) {
    return sanitizeFrame(frame, k, node.limits(), report);
  });
  ResumedPart<ActuatorPart> part(node);
  TelemetryPublisher<ugv_msgs::ActuatorTelemetry> telemetry(node);

  const WriterTo sink{&out, Duty::kSensor};
  long contested_stop_slots = 0;
  node.start({sink}, {frames.source()});
  node.runSlots({sink}, [&](Slot k) {
    int delivered = 0;
    for (const ugv_msgs::ControlFrame& frame : framesAt(node, frames, k)) {
      for (const ugv_msgs::DelayedControlPacket& delayed : frame.packets()) actuator.offer(fromMsg(delayed.packet()), k);
      delivered += static_cast<int>(frame.packets().size());
    }
    // A contested role (real time: lock-step has ended by now) means the
    // controller's packets may be anyone's: stop safely instead.
    const ActuationResult result = node.roleContested() ? contestedStop() : actuator.actuate(k);
    contested_stop_slots += node.roleContested() ? 1 : 0;
    const ugv_msgs::AppliedInputPacket packet = appliedPacket(result, stamper.next(k));
    if (part.publishes(k)) out.writeOrThrow(packet, "the applied input of slot " + std::to_string(k));
    if (node.realtime() && systemClockNs() > node.clock().at(k + 1)) node.figures().countMiss(k, "applied_input");
    const ActuatorRecord row = actuatorRecord(k, result, delivered);
    part.write(k, row);
    if (k >= part.finished()) telemetry.publish(ActuatorTelemetry{row, {}});
    node.setReceiverCounters("sequences", actuator.invalidSequences(), actuator.receiver());
    node.setCounter("contested_stop_slots", contested_stop_slots);
  });
}

}  // namespace
}  // namespace ugv

int main(int argc, char** argv) {
  return ugv::nodeMain(argc, argv,
                       {"Actuator of a distributed UGV run", {},
                        [] { return *ugv::knownRole("actuator"); }, ugv::runActuator});
}
