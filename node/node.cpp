#include "node/node.hpp"

#include <spdlog/spdlog.h>

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <thread>

#include "scenario/command_line.hpp"
#include "scenario/config_error.hpp"
#include "node/config_digest.hpp"
#include "node/incarnation.hpp"
#include "node/node_error.hpp"
#include "node/link_budget.hpp"
#include "node/node_stats.hpp"
#include "node/profile_check.hpp"
#include "node/stop_signal.hpp"

namespace ugv {

namespace {

using Clock = std::chrono::steady_clock;

std::string join(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : "; ") + item;
  return text;
}

template <typename EndpointPointer>
void addUnmatched(const std::pair<EndpointPointer, Duty>& endpoint, const PeerSet& peers,
                  std::vector<std::string>& missing) {
  const SenderId* peer = peers.participantOf(endpoint.second);
  if (peer == nullptr || !endpoint.first->matchedWith(*peer)) {
    missing.push_back("'" + endpoint.first->topicName() + "' not matched with the " +
                      toString(endpoint.second) + " yet");
  }
}

std::vector<std::string> unmatched(const std::vector<WriterTo>& writers, const std::vector<ReaderFrom>& readers,
                                   const PeerSet& peers) {
  std::vector<std::string> missing;
  for (const WriterTo& w : writers) addUnmatched(w, peers, missing);
  for (const ReaderFrom& r : readers) addUnmatched(r, peers, missing);
  return missing;
}

NodeAbort stopped(int signal_number, const std::string& when) {
  return NodeAbort(kExitSignalBase + signal_number,
                   "stopped by signal " + std::to_string(signal_number) + " (" + strsignal(signal_number) + ") " + when);
}

/// The controller, the one process that computes for milliseconds, runs one
/// below the others, so that a long solve never holds up a hop of the slot
/// (packets relayed, inputs applied, the plant stepped) on a busy host.
int realtimePriority(const RunConfig& run, const Role& role) {
  const bool computes = std::find(role.duties.begin(), role.duties.end(), Duty::kController) != role.duties.end();
  return computes ? std::max(0, run.realtime_priority - 1) : run.realtime_priority;
}

/// Real time: run this process, and every thread it starts from now on (the
/// DDS participant's included), at SCHED_FIFO `priority` (run.realtime_priority).
void useRealtimePriority(int priority) {
  if (priority == 0) return;
  sched_param param{};
  param.sched_priority = priority;
  if (const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param)) {
    spdlog::warn("cannot run at real-time priority {} (SCHED_FIFO: {}); deadlines now depend on the host's load "
                 "(run.realtime_priority: needs root or CAP_SYS_NICE)",
                 priority, std::strerror(error));
    return;
  }
  spdlog::info("running at real-time priority {} (SCHED_FIFO)", priority);
}

/// "the actuator runs run 0123... (its top-level keys that differ: seed)", each
/// role of another run heard, and which roles run this one.
std::string foreignRunReport(const PeerSet& peers, const std::string& self, std::uint64_t run_id) {
  std::string text = "processes of another configuration in this DDS domain:";
  for (const auto& [role, foreign] : peers.foreignRuns()) {
    std::string keys;
    for (const std::string& key : foreign.differing_keys) keys += (keys.empty() ? "" : ", ") + key;
    text += fmt::format(" the {} runs run {} (top-level keys that differ: {});", role, foreign.run_id,
                        keys.empty() ? "none, so another build's run id" : keys);
  }
  std::string ours = self;
  for (const std::string& role : peers.boundRoles()) ours += ", " + role;
  return text + fmt::format(" this run, {}, is the one of: {}. Start every host with the same scenario, layers, "
                            "--set and --seed", runIdText(run_id), ours);
}

std::chrono::nanoseconds seconds(double s) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
}

}  // namespace

Node::Node(const NodeOptions& options, const ScenarioConfig& config, Role role, std::uint64_t run_id,
           const ParticipantOptions& participant, int incarnation)
    : config_(config),
      run_id_(run_id),
      limits_(packetLimits(config, run_id)),
      out_dir_(options.out_dir),
      incarnation_(incarnation),
      plant_(std::find(role.duties.begin(), role.duties.end(), Duty::kSensor) != role.duties.end()),
      participant_(participant),
      peers_(std::make_unique<PeerSet>(
          participant_, std::move(role), run_id, rejections_,
          PeerSet::Options{seconds(config.run.peer_timeout_s), realtime(), incarnation,
                           configDigests(config.effective_yaml)})) {}

WriterOptions Node::writerOptions() const {
  WriterOptions options;
  options.delivery = realtime() ? Delivery::kLatestOnly : Delivery::kEverySample;
  if (!realtime()) options.max_samples = kLockstepHistory;
  return options;
}

ReaderOptions Node::readerOptions() const {
  ReaderOptions options;
  options.delivery = realtime() ? Delivery::kLatestOnly : Delivery::kEverySample;
  return options;
}

void Node::start(const std::vector<WriterTo>& writers, const std::vector<ReaderFrom>& readers) {
  const auto begin = Clock::now();
  const auto deadline =
      begin + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config_.run.startup_timeout_s));
  spdlog::info("run {} in DDS domain {}: waiting up to {} s for: {}", runIdText(run_id_), participant_.domainId(),
               config_.run.startup_timeout_s, join(peers_->notReady()));
  bool ready = false;
  auto next_report = begin + std::chrono::seconds(5);
  std::optional<Clock::time_point> foreign_since;
  writers_ = writers;
  for (;;) {
    peers_->poll();
    if (!peers_->foreignRuns().empty()) {
      // Listen a little longer, so that the report names every process heard.
      if (!foreign_since) foreign_since = Clock::now();
      if (Clock::now() - *foreign_since >= kForeignRunWait) {
        throw NodeAbort(kConfigErrorExitCode, foreignRunReport(*peers_, peers_->ownRoleName(), run_id_));
      }
    }
    const std::optional<std::string> running = ready ? std::nullopt : peers_->runningPeer();
    if (running && !realtime() && !rejoining()) {
      throw NodeAbort(kExitStartupTimeout,
                      "the " + *running + " is already running: a lock-step run under way takes a process in only "
                      "as the next incarnation of its role, restarted into the same --out folder");
    }
    if (running && plant_ && realtime()) {
      throw NodeAbort(kExitStartupTimeout, "the " + *running + " is already running: the plant cannot rejoin a "
                                           "real-time run under way (its truth was lost with it)");
    }
    const std::vector<std::string> own = unmatched(writers, readers, *peers_);
    if (own.empty() && !ready) {
      peers_->announce(ugv_msgs::READY);
      ready = true;
      spdlog::debug("endpoints matched after {:.2f} s", std::chrono::duration<double>(Clock::now() - begin).count());
    }
    std::vector<std::string> missing = peers_->notReady();
    if (rejoining() && missing.empty() && !peers_->boundByAll()) {
      missing.push_back("peers that have not yet taken incarnation " + std::to_string(incarnation_) + " of the " +
                        peers_->ownRoleName() + " in");
    }
    checkContest();
    if (own.empty() && missing.empty()) break;
    // Own endpoints tell more only once every peer is there.
    if (missing.empty()) missing = own;
    if (const int signal_number = stopSignal()) throw stopped(signal_number, "while waiting for peers");
    const auto now = Clock::now();
    if (now >= deadline) {
      const long refused = participant_.authenticationFailures();
      throw NodeAbort(kExitStartupTimeout,
                      fmt::format("start-up timeout after {} s (run.startup_timeout_s); missing: {}{}",
                                  config_.run.startup_timeout_s, join(missing),
                                  refused == 0 ? std::string() :
                                  fmt::format("; {} authentication attempts of other participants failed "
                                              "DDS-Security (a certificate of another CA?)", refused)));
    }
    if (now >= next_report) {
      spdlog::info("still waiting for: {}", join(missing));
      next_report += std::chrono::seconds(5);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (realtime()) {
    checkLinkBudget();
    startClock(deadline);
  }
  peers_->announce(ugv_msgs::RUNNING);
  spdlog::info("all peers ready after {:.2f} s; running slots {}..{} {}",
               std::chrono::duration<double>(Clock::now() - begin).count(), first_slot_, config_.totalSlots() - 1,
               realtime() ? fmt::format("in real time from epoch {} ns", clock_->epochNs()) : "in lock-step");
}

void Node::checkLinkBudget() {
  for (const PathBudget& budget : linkBudget(peers_->ownDuties(), peers_->oneWayMs(), config_.ts_s)) {
    figures_.setLinkBudget(budget.path, budget.need_ms, budget.allowed_ms);
    if (budget.fits()) {
      spdlog::info("link budget: {} needs {:.2f} ms of the {:.2f} ms the slot's schedule leaves it", budget.path,
                   budget.need_ms, budget.allowed_ms);
    } else {
      spdlog::warn("link budget: {} needs {:.2f} ms, more than the {:.2f} ms the slot's schedule leaves it: expect "
                   "deadline misses (docs/distributed.md, \"Real-time mode\")",
                   budget.path, budget.need_ms, budget.allowed_ms);
    }
  }
}

void Node::startClock(Clock::time_point deadline) {
  std::int64_t epoch = 0;
  if (plant_) {
    epoch = systemClockNs() + std::chrono::nanoseconds(kStartDelay).count();
    peers_->setStartEpoch(epoch);
  }
  while (epoch == 0) {
    peers_->poll();
    epoch = peers_->startEpochNs();
    if (const int signal_number = stopSignal()) throw stopped(signal_number, "while waiting for the start epoch");
    if (epoch == 0 && Clock::now() >= deadline) {
      throw NodeAbort(kExitStartupTimeout, "start-up timeout: the plant announced no start epoch");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  clock_.emplace(epoch, config_.ts_s);
  // Up to kMaxLateSlots into the run a process still starts at slot 0 and
  // catches up; later it is joining a run under way (a restart).
  const Slot now = clock_->slotAt(systemClockNs());
  first_slot_ = now < kMaxLateSlots ? 0 : now + 1;
}

void Node::noteReplayed(Slot k) {
  replayed_end_ = std::max(replayed_end_, k + 1);
  setCounter("replayed_slots", replayed_end_);
}

void Node::resendToRestarted() {
  for (Duty duty : peers_->takeRebound()) {
    if (!realtime()) resend_pending_.push_back(duty);
  }
  for (auto it = resend_pending_.begin(); it != resend_pending_.end();) {
    const SenderId* consumer = peers_->participantOf(*it);
    bool matched = consumer != nullptr;
    for (const WriterTo& w : writers_) matched = matched && (w.second != *it || w.first->matchedWith(*consumer));
    if (!matched) {
      ++it;
      continue;
    }
    for (const WriterTo& w : writers_) {
      if (w.second == *it && w.first->rewriteLast()) {
        spdlog::info("re-sent the last '{}' to the restarted {} (incarnation {})", w.first->topicName(),
                     toString(*it), peers_->incarnationOf(*it));
      }
    }
    it = resend_pending_.erase(it);
  }
}

void Node::beginSlot(Slot k) {
  slot_ = k;
  peers_->setSlot(k);
  pulse();
}

void Node::checkContest() {
  if (!peers_->contested() || contest_reported_) return;
  if (!realtime()) {
    // Stop here, but stay one contest window, heartbeats going on, so that
    // every peer hears this process's claim too and fails the same way.
    const auto until = Clock::now() + PeerSet::kContestWindow;
    while (Clock::now() < until && stopSignal() == 0) {
      peers_->poll();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    throw NodeAbort(kExitRoleContested, "role contested: " + *peers_->contested());
  }
  contest_reported_ = true;
  spdlog::error("role contested at slot {}: {}; the actuator stops safely and the run is flagged", slot_,
                *peers_->contested());
}

void Node::pulse() {
  if (const int signal_number = stopSignal()) throw stopped(signal_number, "at slot " + std::to_string(slot_));
  peers_->poll();
  checkContest();
  resendToRestarted();
  const double stalled_s = std::chrono::duration<double>(peers_->takeOwnStall()).count();
  if (stalled_s > config_.run.peer_timeout_s && !realtime()) {
    throw NodeAbort(kExitPeerLost,
                    fmt::format("this process stalled for {:.1f} s at slot {} (frozen: nothing of it ran), longer "
                                "than run.peer_timeout_s = {} s, so its peers have given up on it",
                                stalled_s, slot_, config_.run.peer_timeout_s));
  }
  if (stalled_s > 0.0) {
    spdlog::warn("this process stalled for {:.1f} s at slot {} (frozen: nothing of it ran); {}", stalled_s, slot_,
                 stalled_s > config_.run.peer_timeout_s ? "its peers may have taken it for lost; going on"
                                                          : "within run.peer_timeout_s, going on");
  }
  if (realtime()) {
    for (const std::string& lost : peers_->newlyLost()) spdlog::warn("lost peer {} at slot {}; going on", lost, slot_);
  } else if (const std::optional<std::string> lost = peers_->lostPeer()) {
    throw NodeAbort(kExitPeerLost, "lost peer " + *lost + " at slot " + std::to_string(slot_));
  }
}

void Node::runSlots(const std::vector<WriterTo>& writers, const std::function<void(Slot)>& slot) {
  for (Slot k = firstSlot(); k < config().totalSlots(); ++k) {
    beginSlot(k);
    slot(k);
    endSlot(k);
  }
  finish(writers);
}

void Node::finish(const std::vector<WriterTo>& writers) {
  for (const WriterTo& w : writers) {
    if (!w.first->waitForAcknowledgments(std::chrono::seconds(5))) {
      spdlog::warn("not every reader acknowledged '{}' within 5 s", w.first->topicName());
    }
  }
  peers_->announce(ugv_msgs::DONE);
}

int nodeMain(int argc, char** argv, const NodeSpec& spec) {
  CLI::App app{spec.description};
  NodeOptions options;
  addNodeOptions(app, options);
  if (spec.add_options) spec.add_options(app);
  if (const std::optional<int> status = parseCommandLine(app, argc, argv)) return *status;
  const Role role = spec.role();
  spdlog::set_level(spdlog::level::from_str(options.log_level));
  spdlog::set_pattern("[%Y-%m-%d %H:%M:%S.%e] [" + role.name + "] [%^%l%$] %v");

  ScenarioConfig config;
  std::uint64_t run_id = 0;
  ParticipantOptions dds;
  NodeStats stats;
  stats.role = role.name;
  try {
    config = loadScenario(options.scenario);
    run_id = scenarioRunId(config);
    dds = participantOptions(options, role.identity);
    std::error_code error;
    std::filesystem::create_directories(options.out_dir, error);
    if (error) throw ConfigError(options.out_dir, "--out", "a folder this process can create (" + error.message() + ")");
    stats.run_id = runIdText(run_id);
    stats.incarnation = claimIncarnation(options.out_dir, role.name, stats.run_id);
  } catch (const ConfigError& e) {
    spdlog::error("config error: {}", e.what());
    return kConfigErrorExitCode;
  } catch (const std::runtime_error& e) {
    spdlog::error("{}", e.what());
    return kExitRuntimeFailure;
  }
  try {
    writeEffectiveConfig(options.out_dir, config);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitRuntimeFailure;
  }
  if (stats.incarnation > 1) {
    spdlog::warn("restarted: incarnation {} of the {} in {}; the earlier ones' files stay as they are", stats.incarnation,
                 role.name, options.out_dir);
  }
  stats.exit_code = kNoFinalReport;
  stats.outcome = "no final report (killed, or still running)";
  writeNodeStats(options.out_dir, stats);

  installStopHandlers();
  if (config.run.mode == RunMode::kRealtime) useRealtimePriority(realtimePriority(config.run, role));
  std::unique_ptr<Node> node;
  try {
    node = std::make_unique<Node>(options, config, role, run_id, dds, stats.incarnation);
    spec.run(*node);
    stats.exit_code = 0;
    stats.outcome = "finished " + std::to_string(node->slotsRun()) + " slots";
    spdlog::info("{}", stats.outcome);
  } catch (const NodeAbort& e) {
    stats.exit_code = e.exitCode();
    stats.outcome = e.what();
    spdlog::error("{} (exit {})", stats.outcome, stats.exit_code);
  } catch (const std::exception& e) {
    stats.exit_code = kExitRuntimeFailure;
    stats.outcome = e.what();
    spdlog::error("run failed: {}", stats.outcome);
  }
  if (node) {
    stats.first_slot = node->firstSlot();
    stats.slots = node->slotsRun();
    stats.rejected = node->rejections().counts();
    stats.counters = node->counters();
    stats.secure = node->participant().secure();
    stats.role_contested = node->peers().contested().has_value();
    if (node->participant().secure()) {
      stats.counters["failed_authentications"] = node->participant().authenticationFailures();
    }
    if (stats.role_contested && stats.exit_code == 0) {
      stats.exit_code = kExitRoleContested;
      stats.outcome += "; role contested: " + *node->peers().contested();
    }
    if (node->realtime()) {
      stats.figures = node->figures().summary(node->firstSlot(), node->slotsDone());
      if (node->hasClock()) stats.epoch_ns = node->clock().epochNs();
      stats.missed_slots = node->figures().missedSlotList(node->firstSlot(), node->slotsDone());
      const double missed = stats.figures.at("deadline_miss_fraction");
      if (missed > config.run.max_deadline_miss_fraction) {
        spdlog::warn("degraded real-time run: missed {:.2f} % of the deadlines (run.max_deadline_miss_fraction {:.2f} %)",
                     missed * 100.0, config.run.max_deadline_miss_fraction * 100.0);
      }
    }
    if (node->rejections().total() > 0) {
      spdlog::warn("refused {} packets in all (see {})", node->rejections().total(),
                   incarnationFile(statsFileName(role.name), stats.incarnation));
    }
  }
  try {
    writeNodeStats(options.out_dir, stats);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    if (stats.exit_code == 0) stats.exit_code = kExitRuntimeFailure;
  }
  return stats.exit_code;
}

}  // namespace ugv
