// Who is in a distributed run, and whether they are still there.
//
// A run has five duties: the sensor (plant), the S->C link, the controller,
// the C->A link and the actuator. A process has a role that covers one or
// more of them: "sensor", "channel" (both links), "channel-s2c",
// "channel-c2a", "controller", "actuator".
//
// Every process announces its role on the status topic of its identity
// (statusTopic(): one per certificate of deploy/security/make_pki.sh, so that
// under --secure DDS access control lets only the holder of a role's
// certificate write its claims): at once, then every kHeartbeatPeriod from a
// background thread (so a process busy computing still sounds alive; every
// kStartupHeartbeatPeriod until it runs), whenever its state changes, and
// when it binds a new peer. A role claimed on another identity's topic is
// refused (not_permitted) and never binds. The first participant heard
// claiming a duty is bound to it: from then on only packets written by that
// participant count as the duty's (isFrom). Anyone else claiming a bound duty
// (or this process's own) while its holder is alive is refused as a foreign
// sender and makes the role contested (contested()): two participants claim
// it, so nobody can tell which is the launcher's. Statuses of another run
// (run id) are refused too; one that carries configuration digests is a
// process started with another configuration, and foreignRuns() names it
// with the top-level keys that differ (node/config_digest.hpp).
//
// Restarts. Every status carries its sender's incarnation. A new
// participant of the same role with a higher incarnation than the bound
// one's is its successor: once the bound one has been silent for
// kRestartSilence it takes over the duty (a restarted process, in either
// mode); if the bound one speaks again after the successor was first heard,
// both are alive and the role is contested (a hijack, or a restart of a
// process that was not dead). A claim without a higher incarnation contests
// as above. With rebind_lost (real time), any new participant of the role
// also takes over a duty whose bound peer is lost (silent for over the
// silence limit, run.peer_timeout_s), e.g. a process restarted into another
// --out folder. Each status also says which incarnation its sender has
// bound to each duty (boundByAll()), so a restarted process knows when its
// peers take its packets.
// Time in which this process was itself frozen (StallDetector) does not count
// as its peers' silence: after a stall each peer's last status is taken as
// that much later, and takeOwnStall() tells the owner how long it stalled.
// The plant's statuses carry the run's start epoch in real-time mode.
//
// Not copyable. poll(), notReady(), lostPeer() and isFrom() belong to the
// owner's thread; the heartbeat thread only publishes.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/endpoints.hpp"
#include "common/dds/packet_header.hpp"
#include "node/config_digest.hpp"
#include "node/rejections.hpp"
#include "node/stall_detector.hpp"

namespace ugv {

enum class Duty { kSensor, kS2cLink, kController, kC2aLink, kActuator };

/// "sensor", "channel (s2c link)", "controller", "channel (c2a link)", "actuator".
const char* toString(Duty duty);

/// "sensor_to_channel", "channel_to_controller", "controller_to_channel",
/// "channel_to_actuator", "actuator_to_plant": the hop a packet written by
/// `producer` travels.
const char* hopFrom(Duty producer);

struct Role {
  std::string name;
  std::vector<Duty> duties;
  /// Whose certificate the role runs under (make_pki.sh): "sensor",
  /// "channel" (for the split links too), "controller", "actuator".
  std::string identity;
};

/// The identities of the roles, each with a status topic.
const std::vector<std::string>& roleIdentities();
/// "ugv/peer_status/<identity>": where the roles of `identity` announce
/// themselves (deploy/security/make_pki.sh grants its write to that identity).
std::string statusTopic(const std::string& identity);

/// The role called `name`, or nullopt if no such role exists.
std::optional<Role> knownRole(const std::string& name);

class PeerSet {
 public:
  static constexpr std::chrono::milliseconds kHeartbeatPeriod{200};
  /// Until it runs (STARTING, READY) a process announces itself four times
  /// as often, and it answers a newly bound peer at once, so that a
  /// restarted process and its peers find each other within tens of ms of
  /// matching, not a heartbeat period.
  static constexpr std::chrono::milliseconds kStartupHeartbeatPeriod{50};
  /// A second claim of a duty contests it when the duty's holder was heard
  /// within this long (five heartbeats): both are there.
  static constexpr std::chrono::milliseconds kContestWindow{1000};
  /// A gap of this long in which none of this process's threads ran is a
  /// stall of the process (2.5 heartbeat periods: more than a busy host's
  /// scheduling delays, less than any silence limit).
  static constexpr std::chrono::milliseconds kStallThreshold{500};

  /// A successor (a higher incarnation of the bound peer's role) takes over
  /// once the bound one has been silent this long: two heartbeat periods, so
  /// a live holder has spoken at least once meanwhile.
  static constexpr std::chrono::milliseconds kRestartSilence{400};

  struct Options {
    /// A running peer not heard from for this long is lost
    /// (run.peer_timeout_s; at least kStallThreshold).
    std::chrono::nanoseconds silence_limit{std::chrono::milliseconds(2500)};
    /// Real time: a new participant of a lost peer's role takes over its duty.
    bool rebind_lost = false;
    /// This process's incarnation (node/incarnation.hpp), announced.
    int incarnation = 1;
    /// This run's configuration, announced (node/config_digest.hpp).
    ConfigDigests digests;
  };

  /// A process of another run id heard in the domain.
  struct ForeignRun {
    std::string run_id;  ///< hex, as runIdText()
    /// Top-level keys whose digests differ from this process's.
    std::vector<std::string> differing_keys;
  };

  PeerSet(const DdsParticipant& participant, Role self, std::uint64_t run_id, RejectionLog& rejections,
          Options options);
  ~PeerSet();
  PeerSet(const PeerSet&) = delete;
  PeerSet& operator=(const PeerSet&) = delete;

  /// Sets this process's state and publishes it at once; DONE also waits
  /// (up to 1 s) until every peer has acknowledged it.
  void announce(ugv_msgs::PeerState state);
  /// The slot this process is at, carried by its heartbeats.
  void setSlot(Slot slot) { slot_ = slot; }
  /// The start epoch this process announces (real time, the plant only).
  void setStartEpoch(std::int64_t epoch_ns) { start_epoch_ns_ = epoch_ns; }
  /// The start epoch announced by the sensor (plant) peer; 0 if none yet.
  std::int64_t startEpochNs() const;

  /// Takes the statuses received so far.
  void poll();
  /// The other duties not yet served by a READY (or later) peer, each with
  /// what is known about it, e.g. "controller (no status heard)".
  std::vector<std::string> notReady() const;
  /// How long this process was frozen since the last call (zero if it was
  /// not), as found by poll(), lostPeer() and newlyLost().
  std::chrono::steady_clock::duration takeOwnStall();
  /// A bound peer already RUNNING (or DONE), named; nullopt if none. Seen
  /// before this process is READY, the run started without it.
  std::optional<std::string> runningPeer() const;
  /// A bound peer that is not DONE and silent for over the silence limit, named
  /// with its duty and silence; nullopt if none. Time this process was
  /// frozen up to the moment of judging is taken off the silences first.
  std::optional<std::string> lostPeer();
  /// The lost peers (as lostPeer()) not returned by an earlier call.
  std::vector<std::string> newlyLost();
  /// True when `sender` belongs to the participant bound to `duty`.
  bool isFrom(Duty duty, const SenderId& sender) const;
  /// The participant bound to `duty` (a SenderId of it); nullptr if none.
  const SenderId* participantOf(Duty duty) const;
  /// The first contested claim heard, e.g. "a second participant claims to
  /// be the controller"; nullopt if none. Once set it stays set.
  const std::optional<std::string>& contested() const { return contested_; }
  /// Processes of another run that announced their configuration, by role
  /// ("actuator"), the first heard of each.
  const std::map<std::string, ForeignRun>& foreignRuns() const { return foreign_runs_; }
  /// The roles of this run heard so far, bound or not ("sensor", ...).
  std::vector<std::string> boundRoles() const;
  /// True when every bound peer's last status says it has bound this
  /// process's incarnation to each of this process's duties it has bound.
  bool boundByAll() const;
  /// The duties bound anew to a restarted peer since the last call.
  std::vector<Duty> takeRebound();
  /// The incarnation of the peer bound to `duty`; 0 if none.
  int incarnationOf(Duty duty) const;
  /// Per duty of a bound peer: the median one-way time, ms, of its first
  /// statuses (kOneWaySamples at most: arrival stamp minus sender stamp,
  /// meaningful where the clocks are synchronised). For the link budget.
  std::map<Duty, double> oneWayMs() const;
  static constexpr std::size_t kOneWaySamples = 50;
  /// The duties this process serves.
  const std::vector<Duty>& ownDuties() const { return self_.duties; }
  const std::string& ownRoleName() const { return self_.name; }

 private:
  using Clock = std::chrono::steady_clock;
  struct Peer {
    std::string role;
    SenderId sender;
    HeaderValidator validator;
    ugv_msgs::PeerState state = ugv_msgs::STARTING;
    Clock::time_point last_heard;
    std::int64_t start_epoch_ns = 0;
    bool reported_lost = false;
    std::vector<double> one_way_ms{};  ///< of its first kOneWaySamples statuses
    int incarnation = 0;
    /// Its last status's bound_incarnations, by duty index.
    std::vector<int> bound_incarnations{};
    /// A higher incarnation of its role heard while it was alive: it takes
    /// over after kRestartSilence, unless this one speaks again first.
    struct Successor {
      SenderId sender;
      int incarnation = 0;
      Clock::time_point first_heard;
    };
    std::optional<Successor> successor{};
  };

  void publish();
  void heartbeatLoop();
  void accept(const Received<ugv_msgs::PeerStatus>& status, const std::string& topic,
              const std::string& identity);
  /// Refuses `claim` of `duty` by a participant that is not its holder;
  /// contests the duty when the holder is alive.
  void refuseClaim(const std::string& topic, Duty duty, const std::string& claim);
  const Peer* peerFor(Duty duty) const;
  bool isLost(const Peer& peer, Clock::time_point now) const;
  /// The index of the bound peer of `role_name`'s duties, if it is of that
  /// role; peers_.size() if none.
  std::size_t holderOf(const Role& role, const std::string& role_name) const;
  /// Binds the holder's duties to a new participant of its role.
  void rebind(std::size_t holder, const Received<ugv_msgs::PeerStatus>& status, const std::string& why);
  /// Records a status of another run that announced its configuration.
  void noteForeignRun(const ugv_msgs::PeerStatus& status, const std::string& role_name);
  /// Publishes which incarnation is bound to each duty (bound_incarnations).
  void updateBound();

  Role self_;
  SenderId own_id_;
  std::uint64_t run_id_;
  RejectionLog& rejections_;
  Options options_;
  std::map<std::string, ForeignRun> foreign_runs_;
  std::vector<Duty> rebound_;  ///< not yet taken
  bool answer_ = false;        ///< a peer bound by this poll(): publish at its end
  /// Takes the time this process was frozen up to `now` off every peer's
  /// silence and adds it to own_stall_.
  void absorbOwnStall(Clock::time_point now);

  StallDetector stall_detector_{kStallThreshold};
  Clock::duration own_stall_{0};  ///< found by absorbOwnStall(), not yet taken
  Writer<ugv_msgs::PeerStatus> writer_;
  /// One per identity, in roleIdentities() order.
  std::vector<std::unique_ptr<Reader<ugv_msgs::PeerStatus>>> readers_;
  std::optional<std::string> contested_;
  std::vector<Peer> peers_;       ///< one per participant bound to a duty
  std::map<Duty, std::size_t> bound_;  ///< duty -> index in peers_

  std::mutex publish_mutex_;  ///< stamper_ and the state published
  PacketStamper stamper_;
  ugv_msgs::PeerState state_ = ugv_msgs::STARTING;
  std::atomic<Slot> slot_{0};
  std::atomic<std::int64_t> start_epoch_ns_{0};
  std::vector<std::int32_t> bound_incarnations_;  ///< published; under publish_mutex_
  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  bool stopping_ = false;
  std::thread heartbeat_;
};

}  // namespace ugv
