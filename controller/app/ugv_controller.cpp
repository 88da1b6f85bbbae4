// ugv_controller: the controller end of a distributed run. Each slot k it
// waits for the channel's SensorFrame of slot k, runs ControllerStation::onSlot
// (smart receiver + the scenario's controller, as ugv_sim) and publishes the
// ControlPacket of slot k. In real time it starts slot k on the clock, takes
// every frame in by kFrameWait (node/slot_clock.hpp; returning as soon as
// the one of slot k is in), plans by kPlanDeadline (and within
// controller.mpc.max_solve_time_ms of the plan's start, if set) and publishes; a
// packet published after kControlDeadline is a deadline miss (a controller
// behind the clock catches up: its frames are already in), and a plan the cap
// cut short counts in time_capped_plans. In real time it also writes, each
// slot, the estimate and the plan it sent to controller.plan_checkpoint
// (controller/estimation/rejoin_prior.hpp). A restarted controller joining a
// run under way starts its MPC at the next slot from its predecessor's
// checkpoint carried forward (or, without one, from an uninformative prior)
// and holds the vehicle with stop sequences until its estimate is
// trustworthy (controller.rejoin.*, controller/estimation/estimate_trust.hpp),
// counting the held slots (counter held_slots; rejoined_from_plan 1 when it
// started from the checkpoint, rejoin_prior_discarded 1 when a reading then
// contradicted it); it writes controller.<n>.csv
// (node/incarnation.hpp). Options and exit statuses: node/node.hpp,
// node_error.hpp; --help.
#include <spdlog/spdlog.h>

#include "scenario/controller_factory.hpp"
#include "common/atomic_file.hpp"
#include "common/file_text.hpp"
#include "common/dds/converters.hpp"
#include "node/csv_part.hpp"
#include "node/inbox.hpp"
#include "node/part_history.hpp"
#include "node/resumed_part.hpp"
#include "node/run_parts.hpp"
#include "node/telemetry_publisher.hpp"
#include "controller/controller_station.hpp"
#include "controller/estimation/rejoin_prior.hpp"
#include "controller/mpc/mpc_controller.hpp"

namespace ugv {
namespace {

using FrameInbox = Inbox<ugv_msgs::SensorFrame>;

/// Beside the parts in --out: the real-time controller's last decision, for
/// its next incarnation (rejoin_prior.hpp).
std::string planCheckpointPath(const Node& node) { return node.outDir() + "/controller.plan_checkpoint"; }

/// The prior of a controller joining at `join_slot`: its predecessor's
/// checkpoint carried forward, if there is a valid one from before.
std::optional<InformedPrior> informedPrior(const Node& node, Slot join_slot, const EkfOptions& ekf) {
  const std::optional<std::string> text = readFileText(planCheckpointPath(node));
  if (!text) return std::nullopt;
  const std::optional<PlanCheckpoint> checkpoint = parsePlanCheckpoint(*text);
  std::optional<InformedPrior> prior;
  if (checkpoint && checkpoint->run_id == node.runId()) prior = carryForward(*checkpoint, join_slot, ekf);
  if (!prior) {
    spdlog::warn("rejoining: {} is not a checkpoint of this run from before slot {}: ignored",
                 planCheckpointPath(node), join_slot);
    return std::nullopt;
  }
  spdlog::info("rejoining: prior from the plan sent at slot {}, carried {} slots: ({:.3f}, {:.3f}) m, {:.1f} deg, "
               "std ({:.3f}, {:.3f}) m, {:.1f} deg",
               checkpoint->slot, join_slot - checkpoint->slot, prior->pose.x, prior->pose.y,
               prior->pose.theta * 180.0 / kPi, prior->std[0], prior->std[1], prior->std[2] * 180.0 / kPi);
  return prior;
}

/// The frames to use at slot k: lock-step the one of slot k; real time every
/// frame in by the wait (all of them for slots up to k).
std::vector<ugv_msgs::SensorFrame> framesAt(Node& node, FrameInbox& frames, Slot k) {
  if (node.realtime()) {
    SlotClock::sleepUntil(node.clock().at(k));
    return frames.collect(k, node.clock().at(k, kFrameWait), true);
  }
  std::vector<ugv_msgs::SensorFrame> out;
  if (std::optional<ugv_msgs::SensorFrame> frame = frames.await(k).packet) out.push_back(std::move(*frame));
  return out;
}

/// When the controller must have decided at slot k: in real time the slot's
/// kPlanDeadline, however late its frame came (a frame in at kFrameWait leaves
/// (kPlanDeadline - kFrameWait) Ts); none in lock-step.
Deadline slotDeadline(Node& node, Slot k) {
  if (!node.realtime()) return Deadline();
  return Deadline::within(static_cast<double>(node.clock().at(k, kPlanDeadline) - systemClockNs()) * 1e-6);
}

/// The scenario's controller; in real time its path guide adopts a window
/// late rather than wait for it (counted in metrics.yaml), and it starts at
/// the slot this process joins the run.
std::unique_ptr<Controller> controllerFor(Node& node) {
  ScenarioConfig c = node.config();
  if (node.realtime()) c.controller.mpc.guidance.path.planner.wait_for_plans = false;
  if (node.firstSlot() > 0 && c.controller.algorithm != ControllerAlgorithm::kMpc) {
    throw std::runtime_error(std::string("joining a run under way needs controller.algorithm mpc, not ") +
                             toString(c.controller.algorithm));
  }
  c.controller.estimator.first_slot = node.firstSlot();
  if (node.firstSlot() > 0) {
    // The heading the previous incarnation last estimated, if its part is here.
    const PartHistory<ControllerPart> earlier = readPartHistory<ControllerPart>(node.outDir());
    if (!earlier.rows.empty()) {
      c.controller.rejoin.last_heading_rad = earlier.rows.rbegin()->second.estimate.theta;
      spdlog::info("rejoining: prior heading {:.1f} deg, the last estimate of slot {}",
                   *c.controller.rejoin.last_heading_rad * 180.0 / kPi, earlier.rows.rbegin()->first);
    }
    c.controller.rejoin.informed_prior = informedPrior(node, node.firstSlot(), c.controller.estimator.ekf);
    node.setCounter("rejoined_from_plan", c.controller.rejoin.informed_prior ? 1 : 0);
  }
  return makeController(c);
}

void runController(Node& node) {
  Writer<ugv_msgs::ControlPacket> out(node.participant(), node.writerOptions());
  PacketStamper stamper(node.runId());
  FrameInbox frames(node, Duty::kS2cLink, [&node](auto& frame, Slot k, const InnerReport& report) {
    return sanitizeFrame(frame, k, node.limits(), report);
  });

  const WriterTo sink{&out, Duty::kC2aLink};
  // The part exists before start-up, so that a run that fails there (a
  // contested role) still has every part to merge, with no slot.
  ResumedPart<ControllerPart> part(node);
  TelemetryPublisher<ugv_msgs::ControllerTelemetry> telemetry(node);
  node.start({sink}, {frames.source()});
  ControllerStation station(controllerFor(node));
  // A restarted MPC, whose prior from the checkpoint a reading may discard.
  const auto* rejoining = node.firstSlot() > 0 ? dynamic_cast<const MpcController*>(&station.controller()) : nullptr;
  bool prior_discarded = false;
  long held_slots = 0;
  long time_capped_plans = 0;
  node.runSlots({sink}, [&](Slot k) {
    std::vector<SensorReading> readings;
    for (const ugv_msgs::SensorFrame& frame : framesAt(node, frames, k)) {
      for (const ugv_msgs::DelayedSensorPacket& delayed : frame.packets()) readings.push_back(fromMsg(delayed.packet()));
    }
    const int delivered = static_cast<int>(readings.size());
    const StationDecision decision = station.onSlot(k, std::move(readings), slotDeadline(node, k));
    const SolverInfo solver{decision.compute_ms, decision.decision.status_code, decision.decision.iterations};
    const ugv_msgs::ControlPacket packet = toMsg(decision.decision.sequence, stamper.next(k), solver);
    if (part.publishes(k)) out.writeOrThrow(packet, "the control packet of slot " + std::to_string(k));
    if (node.realtime() && systemClockNs() > node.clock().at(k, kControlDeadline)) node.figures().countMiss(k, "control");
    if (node.realtime() && part.publishes(k) && decision.decision.covariance) {
      writeFileAtomically(planCheckpointPath(node),
                          formatPlanCheckpoint({node.runId(), k, decision.decision.estimate,
                                                *decision.decision.covariance, decision.decision.sequence.inputs}));
    }
    const ControllerRecord row = controllerRecord(k, decision, delivered);
    part.write(k, row);
    if (k >= part.finished()) {
      telemetry.publish(controllerTelemetry(row, decision.decision, node.config().robot.safety_radius_m));
    }
    held_slots += decision.decision.status_code == kHeldStatusCode ? 1 : 0;
    node.setCounter("held_slots", held_slots);
    time_capped_plans += decision.decision.time_capped ? 1 : 0;
    node.setCounter("time_capped_plans", time_capped_plans);
    if (rejoining && rejoining->informedPriorDiscarded() && !prior_discarded) {
      prior_discarded = true;
      node.setCounter("rejoin_prior_discarded", 1);
      spdlog::warn("rejoining: a reading at slot {} contradicted the prior from the checkpoint: starting again from "
                   "the uninformative prior", k);
    }
    node.setReceiverCounters("readings", station.invalidReadings(), station.receiver());
  });
}

}  // namespace
}  // namespace ugv

int main(int argc, char** argv) {
  return ugv::nodeMain(argc, argv,
                       {"Controller station of a distributed UGV run", {},
                        [] { return *ugv::knownRole("controller"); }, ugv::runController});
}
