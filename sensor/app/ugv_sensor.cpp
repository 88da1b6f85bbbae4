// ugv_sensor: the plant end of a distributed run. Each slot k it senses s_k
// and the obstacles (SensorStation, as ugv_sim), publishes the SensorPacket,
// waits for the actuator's AppliedInputPacket of slot k and steps the plant
// with it. Writes sensor.csv (truth and reference per slot). Options and exit
// statuses: common/node/node.hpp, node_error.hpp; --help.
#include "common/dds/converters.hpp"
#include "common/node/csv_part.hpp"
#include "common/node/inbox.hpp"
#include "common/node/run_parts.hpp"
#include "common/reference.hpp"
#include "sensor/sensor_station.hpp"

namespace ugv {
namespace {

void runSensor(Node& node) {
  const ScenarioConfig& c = node.config();
  SensorStation station(c.plant, c.sensor, c.obstacles, c.seed);
  const ReferenceTrajectory reference(c.reference);
  Writer<ugv_msgs::SensorPacket> out(node.participant());
  PacketStamper stamper(node.runId());
  Inbox<ugv_msgs::AppliedInputPacket> applied(
      node, Duty::kActuator, [&node](auto& packet, Slot, const InnerReport&) { return checkContent(packet, node.limits()); });
  PartWriter<SensorPart> part(node.outDir());
  long invalid_inputs = 0;

  const WriterTo sink{&out, Duty::kS2cLink};
  node.start({sink}, {applied.source()});
  for (Slot k = 0; k < c.totalSlots(); ++k) {
    node.beginSlot(k);
    SensorPart row;
    row.slot = k;
    row.time_s = static_cast<double>(k) * c.ts_s;
    row.truth = station.plant().pose();
    row.reference = reference.poseAt(row.time_s);
    if (!out.write(toMsg(station.sense(), stamper.next(k)))) {
      throw std::runtime_error("could not publish the sensor packet of slot " + std::to_string(k));
    }
    const SlotInput<ugv_msgs::AppliedInputPacket> input = applied.await(k);
    // A refused applied input stops the vehicle for the slot; never applied.
    invalid_inputs += input.packet ? 0 : 1;
    station.step(input.packet ? Input{input.packet->v(), input.packet->omega()} : Input{});
    part.write(row);
    node.setCounter("invalid_applied_inputs", invalid_inputs);
    node.endSlot(k);
  }
  node.finish({sink});
}

}  // namespace
}  // namespace ugv

int main(int argc, char** argv) {
  return ugv::nodeMain(argc, argv,
                       {"Plant and beacon sensor of a distributed UGV run (lock-step)", {},
                        [] { return *ugv::knownRole("sensor"); }, ugv::runSensor});
}
