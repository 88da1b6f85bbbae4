// The process shell shared by ugv_sensor, ugv_channel, ugv_controller and
// ugv_actuator: command line, scenario, DDS participant, peers, start-up,
// liveness, signals, stats. A role's main() only says what the process is
// (NodeSpec) and runs its slot loop with the Node it is given:
//
//   node.start({{writer, consumer duty}...}, {inbox.source()...});
//   for (Slot k = 0; k < total; ++k) {
//     node.beginSlot(k);
//     ... inbox.await(k) ...   // polls node.pulse() between waits
//     node.endSlot(k);
//   }
//   node.finish({{writer, consumer duty}...});   // acknowledged, then DONE
//
// nodeMain() maps how the run ended to the exit status (node_error.hpp) and
// always writes <out>/<role>.stats.yaml.
//
// Lock-step now; real time will start slot k at a start epoch announced by
// the plant (PeerStatus::start_epoch_ns) instead of on the input's arrival.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/config/scenario_config.hpp"
#include "common/dds/endpoints.hpp"
#include "common/node/node_options.hpp"
#include "common/node/packet_checks.hpp"
#include "common/node/peers.hpp"
#include "common/node/rejections.hpp"

namespace ugv {

/// An endpoint of this process and the duty of the peer at its other end.
using WriterTo = std::pair<const detail::WriterBase*, Duty>;
using ReaderFrom = std::pair<const detail::ReaderBase*, Duty>;

class Node {
 public:
  Node(const NodeOptions& options, const ScenarioConfig& config, Role role, std::uint64_t run_id,
       const ParticipantOptions& participant);

  const ScenarioConfig& config() const { return config_; }
  std::uint64_t runId() const { return run_id_; }
  const PacketLimits& limits() const { return limits_; }
  const DdsParticipant& participant() const { return participant_; }
  const std::string& outDir() const { return out_dir_; }
  PeerSet& peers() { return *peers_; }
  RejectionLog& rejections() { return rejections_; }

  /// Waits until each given endpoint is matched with the participant bound
  /// to its duty (then this process is READY) and every other duty is
  /// served by a READY peer, logging whom it waits for; then RUNNING. So no
  /// packet is written before its reader can get it, even with strangers on
  /// the topics. Throws NodeAbort(kExitStartupTimeout) naming what is
  /// missing after run.startup_timeout_s, or NodeAbort on a stop signal.
  void start(const std::vector<WriterTo>& writers, const std::vector<ReaderFrom>& readers);
  void beginSlot(Slot k);
  /// Slot k is finished and its rows written.
  void endSlot(Slot k) { slots_done_ = k + 1; }
  /// Called between waits: throws NodeAbort on a stop signal
  /// (128 + signal) or a lost peer (kExitPeerLost).
  void pulse();
  /// Waits (up to 5 s each) until the peers acknowledged everything the
  /// writers sent, then announces DONE.
  void finish(const std::vector<WriterTo>& writers);

  long slotsDone() const { return slots_done_; }
  /// A role's own figure for the stats file (e.g. invalid readings).
  void setCounter(const std::string& name, long value) { counters_[name] = value; }
  const std::map<std::string, long>& counters() const { return counters_; }

 private:
  ScenarioConfig config_;
  std::uint64_t run_id_;
  PacketLimits limits_;
  std::string out_dir_;
  RejectionLog rejections_;
  DdsParticipant participant_;
  std::unique_ptr<PeerSet> peers_;
  long slots_done_ = 0;
  Slot slot_ = 0;
  std::map<std::string, long> counters_;
};

struct NodeSpec {
  std::string description;  ///< --help text
  /// Adds the role's own options; may be empty.
  std::function<void(CLI::App&)> add_options;
  /// The role, once the command line is parsed.
  std::function<Role()> role;
  /// The run: start, the slot loop, finish.
  std::function<void(Node&)> run;
};

/// The whole process; returns its exit status.
int nodeMain(int argc, char** argv, const NodeSpec& spec);

}  // namespace ugv
