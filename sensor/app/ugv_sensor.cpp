// ugv_sensor: the plant end of a distributed run. Each slot k it senses s_k
// and the obstacles (SensorStation, as ugv_sim), publishes the SensorPacket,
// waits for the actuator's AppliedInputPacket of slot k and steps the plant
// with it. In real time it publishes at the start of slot k and steps at its
// end with the input of slot k received by then; if none came it counts a
// deadline miss and drives on with the last input it applied, up to the
// base's command timeout, then stops (SensorStation, robot.command_timeout_ms). Writes
// sensor.csv (truth and reference per slot). Options and exit statuses:
// node/node.hpp, node_error.hpp; --help.
#include "common/dds/converters.hpp"
#include "node/csv_part.hpp"
#include "node/inbox.hpp"
#include "node/resumed_part.hpp"
#include "node/run_parts.hpp"
#include "node/telemetry_publisher.hpp"
#include "common/reference.hpp"
#include "sensor/sensor_station.hpp"

namespace ugv {
namespace {

using AppliedInbox = Inbox<ugv_msgs::AppliedInputPacket>;

/// Real time: the applied input of slot k received by the end of slot k.
std::optional<ugv_msgs::AppliedInputPacket> appliedInTime(Node& node, AppliedInbox& applied, Slot k) {
  std::optional<ugv_msgs::AppliedInputPacket> input;
  for (ugv_msgs::AppliedInputPacket& packet : applied.collect(k, node.clock().at(k + 1), false)) {
    if (packet.header().generation_slot() == k) input = std::move(packet);
  }
  SlotClock::sleepUntil(node.clock().at(k + 1));
  if (!input) node.figures().countMiss(k, "applied_input");
  return input;
}

void runSensor(Node& node) {
  const ScenarioConfig& c = node.config();
  SensorStation station(c.plant, c.sensor, c.obstacles, c.seed, c.robot.commandHoldSlots(c.ts_s));
  const ReferenceTrajectory reference(c.reference);
  Writer<ugv_msgs::SensorPacket> out(node.participant(), node.writerOptions());
  PacketStamper stamper(node.runId());
  AppliedInbox applied(
      node, Duty::kActuator, [&node](auto& packet, Slot, const InnerReport&) { return checkContent(packet, node.limits()); });
  ResumedPart<SensorPart> part(node);
  TelemetryPublisher<ugv_msgs::PlantTelemetry> telemetry(node);
  long invalid_inputs = 0;

  const WriterTo sink{&out, Duty::kS2cLink};
  node.start({sink}, {applied.source()});
  node.runSlots({sink}, [&](Slot k) {
    if (node.realtime()) SlotClock::sleepUntil(node.clock().at(k));
    SensorRecord row = station.record(reference);
    const ugv_msgs::SensorPacket packet = toMsg(station.sense(), stamper.next(k));
    if (part.publishes(k)) out.writeOrThrow(packet, "the sensor packet of slot " + std::to_string(k));
    const std::optional<ugv_msgs::AppliedInputPacket> input =
        node.realtime() ? appliedInTime(node, applied, k) : applied.await(k).packet;
    // A refused (or, in real time, missing) applied input is never applied:
    // the slot is driven as SensorStation::step drives a slot without one.
    invalid_inputs += input || node.realtime() ? 0 : 1;
    station.step(input ? std::optional<Input>(Input{input->v(), input->omega()}) : std::nullopt, row);
    part.write(k, row);
    if (k >= part.finished()) telemetry.publish(PlantTelemetry{row, station.obstacles().at(k), {}});
    node.setCounter("invalid_applied_inputs", invalid_inputs);
  });
}

}  // namespace
}  // namespace ugv

int main(int argc, char** argv) {
  return ugv::nodeMain(argc, argv,
                       {"Plant and beacon sensor of a distributed UGV run", {},
                        [] { return *ugv::knownRole("sensor"); }, ugv::runSensor});
}
