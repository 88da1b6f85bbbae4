// The process shell shared by ugv_sensor, ugv_channel, ugv_controller and
// ugv_actuator: command line, scenario, DDS participant, peers, start-up,
// liveness, signals, stats. A role's main() only says what the process is
// (NodeSpec) and runs its slot loop with the Node it is given:
//
//   node.start({{writer, consumer duty}...}, {inbox.source()...});
//   node.runSlots({{writer, consumer duty}...}, [&](Slot k) {
//     ... inbox.await(k) ...   // polls node.pulse() between waits
//   });                        // every slot to the end, acknowledged, then DONE
//
// nodeMain() maps how the run ended to the exit status (node_error.hpp) and
// always writes <out>/<role>.stats.yaml.
//
// Lock-step (run.mode lockstep): slot k starts when its input arrives.
// Real time (run.mode realtime): once all peers are ready the plant announces
// a start epoch kStartDelay ahead (PeerStatus::start_epoch_ns) and slot k
// starts at epoch + k Ts (clock()); a process joining a run under way starts
// at the next slot (firstSlot()); a lost peer is only logged, and a restarted
// one of the same role takes its place (peers.hpp).
//
// Lock-step rejoin: a restarted process (incarnation n > 1 in its --out
// folder, rejoining()) joins a run under way once every peer has taken it in
// (PeerSet::boundByAll()), runs its slot loop from slot 0 again with the
// inputs its earlier incarnations recorded (Inbox, input_journal.hpp) and
// goes on live from the first slot they did not record; its peers wait for
// it (up to run.peer_timeout_s of silence) and re-send it their last packet
// (Writer::rewriteLast) once it has matched. What it publishes and writes
// while it replays: ResumedPart (resumed_part.hpp).
#pragma once

#include <algorithm>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scenario/scenario_config.hpp"
#include "common/dds/endpoints.hpp"
#include "node/node_options.hpp"
#include "node/packet_checks.hpp"
#include "node/peers.hpp"
#include "node/rejections.hpp"
#include "node/slot_clock.hpp"

namespace ugv {

/// An endpoint of this process and the duty of the peer at its other end.
using WriterTo = std::pair<detail::WriterBase*, Duty>;
using ReaderFrom = std::pair<const detail::ReaderBase*, Duty>;

class Node {
 public:
  /// `incarnation`: which process of its role in the --out folder this
  /// is (node/incarnation.hpp; > 1 after a restart).
  Node(const NodeOptions& options, const ScenarioConfig& config, Role role, std::uint64_t run_id,
       const ParticipantOptions& participant, int incarnation = 1);

  const ScenarioConfig& config() const { return config_; }
  std::uint64_t runId() const { return run_id_; }
  const PacketLimits& limits() const { return limits_; }
  const DdsParticipant& participant() const { return participant_; }
  const std::string& outDir() const { return out_dir_; }
  int incarnation() const { return incarnation_; }
  /// Lock-step, incarnation > 1: a restarted process rebuilding its state by
  /// replay.
  bool rejoining() const { return !realtime() && incarnation_ > 1; }
  /// Slot k's input came from an earlier incarnation's journal (counter
  /// replayed_slots: the slots replayed).
  void noteReplayed(Slot k);
  PeerSet& peers() { return *peers_; }
  RejectionLog& rejections() { return rejections_; }
  bool realtime() const { return config_.run.mode == RunMode::kRealtime; }
  /// The QoS of the ring's per-slot topics: every sample in lock-step;
  /// in real time the latest only (best effort), so one sample lost on the
  /// network holds up none of the later ones. Peer status stays reliable.
  WriterOptions writerOptions() const;
  ReaderOptions readerOptions() const;
  /// Lock-step writers keep this many unacknowledged samples: after a
  /// restart the killed process's readers stay matched, holding back every
  /// sample, until its participant's lease ends (4 s in the project's
  /// profiles), and the ring must not block meanwhile (the default, 1000,
  /// is a third of a second of a fast run). Memory is taken only as held.
  static constexpr std::int32_t kLockstepHistory = 20000;
  /// Real time only, after start().
  const SlotClock& clock() const { return *clock_; }
  /// Real time: whether start() has learnt the run's epoch (clock() holds).
  bool hasClock() const { return clock_.has_value(); }
  /// The first slot to run: 0, or in real time the next slot of a run under
  /// way (more than kMaxLateSlots past the epoch).
  Slot firstSlot() const { return first_slot_; }
  RealtimeFigures& figures() { return figures_; }

  /// Waits until each given endpoint is matched with the participant bound
  /// to its duty (then this process is READY) and every other duty is
  /// served by a READY peer, logging whom it waits for; then RUNNING. So no
  /// packet is written before its reader can get it, even with strangers on
  /// the topics. Throws NodeAbort(kExitStartupTimeout) naming what is
  /// missing after run.startup_timeout_s, or NodeAbort on a stop signal.
  /// A peer of another run id that announced its configuration (another
  /// seed or --set on one host) ends it with kConfigErrorExitCode, naming
  /// each such role, its run id and the top-level keys that differ.
  /// In lock-step, a peer found RUNNING before this process is READY means
  /// the run is under way without it: unless it is rejoining(),
  /// kExitStartupTimeout at once, naming that peer; so in real time for the
  /// plant, which cannot rejoin.
  void start(const std::vector<WriterTo>& writers, const std::vector<ReaderFrom>& readers);
  /// How long start() goes on listening once it heard a process of another
  /// run id that announced its configuration, to name every such process,
  /// before it ends with kConfigErrorExitCode: two heartbeat periods.
  static constexpr std::chrono::milliseconds kForeignRunWait{400};
  /// How far ahead of the moment all peers are ready the plant puts slot 0.
  /// A peer that learns the epoch more than kMaxLateSlots after it joins as
  /// a restart (held until its estimate is trusted); 500 ms was too little
  /// over a lossy link: in one of two CI runs of the vehicle / ground
  /// station test (2 ms, 5 % loss) the controller learned it 1.25 s late
  /// and joined at slot 126. 2 s of slack for the peers' status to get
  /// through, once, at the start of a run.
  static constexpr std::chrono::milliseconds kStartDelay{2000};
  /// Runs `slot` for every slot from firstSlot() to the scenario's end
  /// (beginSlot before, endSlot after each), then finish(writers).
  void runSlots(const std::vector<WriterTo>& writers, const std::function<void(Slot)>& slot);
  void beginSlot(Slot k);
  /// Slot k is finished and its rows written.
  void endSlot(Slot k) { slots_done_ = k + 1; }
  /// Called between waits: throws NodeAbort on a stop signal
  /// (128 + signal), a lost peer (kExitPeerLost) or, in lock-step, a
  /// contested role (kExitRoleContested). A process that was itself frozen
  /// (StallDetector) says so: in lock-step, for longer than
  /// run.peer_timeout_s, it ends with kExitPeerLost naming itself (its peers
  /// have ended, naming it); otherwise it logs the stall and goes on.
  void pulse();
  /// A role is contested (PeerSet::contested()): in real time the actuator
  /// stops safely from then on, and the process exits kExitRoleContested.
  bool roleContested() const { return peers_->contested().has_value(); }
  /// Waits (up to 5 s each) until the peers acknowledged everything the
  /// writers sent, then announces DONE.
  void finish(const std::vector<WriterTo>& writers);

  long slotsDone() const { return slots_done_; }
  /// Slots this process finished itself (from firstSlot()).
  long slotsRun() const { return std::max(0L, slots_done_ - static_cast<long>(first_slot_)); }
  /// A role's own figure for the stats file (e.g. invalid readings).
  void setCounter(const std::string& name, long value) { counters_[name] = value; }
  /// The counters of a smart receiver of `packets` (e.g. "readings"):
  /// invalid_<packets> (refused by the checks), stale_ and duplicate_.
  template <typename Receiver>
  void setReceiverCounters(const std::string& packets, long invalid, const Receiver& receiver) {
    setCounter("invalid_" + packets, invalid);
    setCounter("stale_" + packets, receiver.stale());
    setCounter("duplicate_" + packets, receiver.duplicates());
  }
  const std::map<std::string, long>& counters() const { return counters_; }

 private:
  ScenarioConfig config_;
  std::uint64_t run_id_;
  PacketLimits limits_;
  std::string out_dir_;
  int incarnation_;
  bool plant_;  ///< serves the sensor duty: announces the start epoch
  RejectionLog rejections_;
  DdsParticipant participant_;
  std::unique_ptr<PeerSet> peers_;
  /// Real time: logs (warns when it does not fit) and records the link
  /// budget of the paths this process can judge (link_budget.hpp).
  void checkLinkBudget();
  /// Real time: waits for (or, as the plant, sets) the start epoch.
  void startClock(std::chrono::steady_clock::time_point deadline);
  /// Lock-step: once a role is contested, waits a contest window (still
  /// announcing itself) and throws NodeAbort(kExitRoleContested); real time:
  /// logs it once.
  void checkContest();
  bool contest_reported_ = false;
  /// Lock-step: re-sends their last packet to the peers bound anew (a
  /// restarted consumer), each once its reader has matched.
  void resendToRestarted();
  std::vector<WriterTo> writers_;      ///< from start()
  std::vector<Duty> resend_pending_;   ///< consumers bound anew, not yet re-sent to
  Slot replayed_end_ = 0;

  long slots_done_ = 0;
  Slot slot_ = 0;
  Slot first_slot_ = 0;
  std::optional<SlotClock> clock_;
  RealtimeFigures figures_;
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
