// ugv_controller: the controller end of a distributed run. Each slot k it
// waits for the channel's SensorFrame of slot k, runs ControllerStation::onSlot
// (smart receiver + the scenario's controller, as ugv_sim) and publishes the
// ControlPacket of slot k. Writes controller.csv. Options and exit statuses:
// common/node/node.hpp, node_error.hpp; --help.
#include "common/config/controller_factory.hpp"
#include "common/dds/converters.hpp"
#include "common/node/csv_part.hpp"
#include "common/node/inbox.hpp"
#include "common/node/run_parts.hpp"
#include "controller/controller_station.hpp"

namespace ugv {
namespace {

ControllerPart partOf(Slot k, const StationDecision& station, int delivered) {
  ControllerPart row;
  row.slot = k;
  row.estimate = station.decision.estimate;
  if (station.accepted != nullptr) {
    row.meas_slot = station.accepted->generation_slot;
    row.meas_range = station.accepted->measurement.range;
    row.meas_bearing = station.accepted->measurement.bearing;
  }
  row.sensor_age = station.sensor_age;
  row.readings_delivered = delivered;
  row.status = station.decision.status_code;
  row.status_name = station.decision.status;
  row.iterations = station.decision.iterations;
  row.fallback = station.decision.fallback;
  row.compute_ms = station.compute_ms;
  return row;
}

void runController(Node& node) {
  const ScenarioConfig& c = node.config();
  ControllerStation station(makeController(c));
  Writer<ugv_msgs::ControlPacket> out(node.participant());
  PacketStamper stamper(node.runId());
  Inbox<ugv_msgs::SensorFrame> frames(node, Duty::kS2cLink, [&node](auto& frame, Slot k, const InnerReport& report) {
    return sanitizeFrame(frame, k, node.limits(), report);
  });
  PartWriter<ControllerPart> part(node.outDir());

  const WriterTo sink{&out, Duty::kC2aLink};
  node.start({sink}, {frames.source()});
  for (Slot k = 0; k < c.totalSlots(); ++k) {
    node.beginSlot(k);
    const SlotInput<ugv_msgs::SensorFrame> input = frames.await(k);
    std::vector<SensorReading> readings;
    if (input.packet) {
      for (const ugv_msgs::DelayedSensorPacket& delayed : input.packet->packets()) {
        readings.push_back(fromMsg(delayed.packet()));
      }
    }
    const int delivered = static_cast<int>(readings.size());
    const StationDecision decision = station.onSlot(k, std::move(readings));
    const SolverInfo solver{decision.compute_ms, decision.decision.status_code, decision.decision.iterations};
    if (!out.write(toMsg(decision.decision.sequence, stamper.next(k), solver))) {
      throw std::runtime_error("could not publish the control packet of slot " + std::to_string(k));
    }
    part.write(partOf(k, decision, delivered));
    node.setCounter("invalid_readings", station.invalidReadings());
    node.setCounter("stale_readings", station.receiver().stale());
    node.setCounter("duplicate_readings", station.receiver().duplicates());
    node.endSlot(k);
  }
  node.finish({sink});
}

}  // namespace
}  // namespace ugv

int main(int argc, char** argv) {
  return ugv::nodeMain(argc, argv,
                       {"Controller station of a distributed UGV run (lock-step)", {},
                        [] { return *ugv::knownRole("controller"); }, ugv::runController});
}
