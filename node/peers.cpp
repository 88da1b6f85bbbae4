#include "node/peers.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace ugv {

namespace {

constexpr Duty kAllDuties[] = {Duty::kSensor, Duty::kS2cLink, Duty::kController, Duty::kC2aLink,
                               Duty::kActuator};

bool covers(const Role& role, Duty duty) {
  return std::find(role.duties.begin(), role.duties.end(), duty) != role.duties.end();
}

}  // namespace

const char* toString(Duty duty) {
  switch (duty) {
    case Duty::kSensor: return "sensor";
    case Duty::kS2cLink: return "channel (s2c link)";
    case Duty::kController: return "controller";
    case Duty::kC2aLink: return "channel (c2a link)";
    case Duty::kActuator: return "actuator";
  }
  return "unknown";
}

const char* hopFrom(Duty producer) {
  switch (producer) {
    case Duty::kSensor: return "sensor_to_channel";
    case Duty::kS2cLink: return "channel_to_controller";
    case Duty::kController: return "controller_to_channel";
    case Duty::kC2aLink: return "channel_to_actuator";
    case Duty::kActuator: return "actuator_to_plant";
  }
  return "unknown";
}

const std::vector<std::string>& roleIdentities() {
  static const std::vector<std::string> identities = {"sensor", "channel", "controller", "actuator"};
  return identities;
}

std::string statusTopic(const std::string& identity) {
  return std::string(TopicTraits<ugv_msgs::PeerStatus>::kDefaultTopic) + "/" + identity;
}

std::optional<Role> knownRole(const std::string& name) {
  static const Role roles[] = {{"sensor", {Duty::kSensor}, "sensor"},
                               {"channel", {Duty::kS2cLink, Duty::kC2aLink}, "channel"},
                               {"channel-s2c", {Duty::kS2cLink}, "channel"},
                               {"channel-c2a", {Duty::kC2aLink}, "channel"},
                               {"controller", {Duty::kController}, "controller"},
                               {"actuator", {Duty::kActuator}, "actuator"}};
  for (const Role& role : roles) {
    if (role.name == name) return role;
  }
  return std::nullopt;
}

PeerSet::PeerSet(const DdsParticipant& participant, Role self, std::uint64_t run_id, RejectionLog& rejections,
                 Options options)
    : self_(std::move(self)),
      own_id_(participant.id()),
      run_id_(run_id),
      rejections_(rejections),
      options_(std::move(options)),
      writer_(participant, statusTopic(self_.identity)),
      stamper_(run_id),
      bound_incarnations_(std::size(kAllDuties), 0) {
  if (options_.digests.size() > ugv_msgs::MAX_CONFIG_KEYS) {
    throw std::length_error("more top-level configuration keys than a peer status holds");
  }
  for (const std::string& identity : roleIdentities()) {
    readers_.push_back(std::make_unique<Reader<ugv_msgs::PeerStatus>>(participant, statusTopic(identity)));
  }
  publish();
  heartbeat_ = std::thread([this] { heartbeatLoop(); });
}

PeerSet::~PeerSet() {
  {
    const std::lock_guard<std::mutex> lock(stop_mutex_);
    stopping_ = true;
  }
  stop_cv_.notify_all();
  heartbeat_.join();
}

void PeerSet::publish() {
  const std::lock_guard<std::mutex> lock(publish_mutex_);
  ugv_msgs::PeerStatus status;
  status.header(stamper_.next(slot_));
  status.role(self_.name);
  status.state(state_);
  status.start_epoch_ns(start_epoch_ns_);  // 0 in lock-step: slots are not tied to a clock
  status.incarnation(options_.incarnation);
  status.bound_incarnations(bound_incarnations_);
  for (const KeyDigest& digest : options_.digests) {
    ugv_msgs::ConfigKeyDigest entry;
    entry.key(digest.key);
    entry.digest(digest.digest);
    status.config_digests().push_back(entry);
  }
  if (!writer_.write(status)) spdlog::warn("could not publish this process's status in time");
}

void PeerSet::heartbeatLoop() {
  std::unique_lock<std::mutex> lock(stop_mutex_);
  const auto period = [this] {
    const std::lock_guard<std::mutex> state_lock(publish_mutex_);
    return state_ == ugv_msgs::STARTING || state_ == ugv_msgs::READY ? kStartupHeartbeatPeriod : kHeartbeatPeriod;
  };
  while (!stop_cv_.wait_for(lock, period(), [this] { return stopping_; })) {
    lock.unlock();
    stall_detector_.tick();
    publish();
    lock.lock();
  }
}

void PeerSet::announce(ugv_msgs::PeerState state) {
  {
    const std::lock_guard<std::mutex> lock(publish_mutex_);
    state_ = state;
  }
  publish();
  if (state == ugv_msgs::DONE && !writer_.waitForAcknowledgments(std::chrono::seconds(1))) {
    spdlog::debug("not every peer acknowledged the DONE status");
  }
}

void PeerSet::absorbOwnStall(Clock::time_point now) {
  if (const Clock::duration frozen = stall_detector_.takeFrozen(now); frozen > Clock::duration::zero()) {
    // Nothing was heard while this process could not listen: not the peers' silence.
    for (Peer& peer : peers_) peer.last_heard = std::min(now, peer.last_heard + frozen);
    own_stall_ += frozen;
  }
}

void PeerSet::poll() {
  absorbOwnStall(Clock::now());
  for (std::size_t i = 0; i < readers_.size(); ++i) {
    for (const Received<ugv_msgs::PeerStatus>& status : readers_[i]->takeAllWithSenders()) {
      accept(status, readers_[i]->topicName(), roleIdentities()[i]);
    }
  }
  if (answer_) publish();  // a newcomer hears this process without waiting for a heartbeat
  answer_ = false;
}

void PeerSet::refuseClaim(const std::string& topic, Duty duty, const std::string& claim) {
  rejections_.reject(topic, {Rejection::kForeignSender, claim});
  const Peer* holder = peerFor(duty);  // nullptr: the duty is this process's own
  const bool holder_alive = holder == nullptr || Clock::now() - holder->last_heard <= kContestWindow;
  if (contested_ || !holder_alive || (holder != nullptr && holder->state == ugv_msgs::DONE)) return;
  contested_ = claim + (holder == nullptr ? " (this process's own role)" : "");
  spdlog::error("role contested: {}; only --secure authenticates who is who", *contested_);
}

void PeerSet::accept(const Received<ugv_msgs::PeerStatus>& received, const std::string& topic,
                     const std::string& identity) {
  const ugv_msgs::PeerStatus& status = received.sample;
  if (received.sender.sameParticipant(own_id_)) return;
  const std::string role_name = status.role().to_string();
  if (status.header().run_id() != run_id_) {
    rejections_.reject(topic, {Rejection::kWrongRun, "status of a '" + role_name + "' of another run"});
    noteForeignRun(status, role_name);
    return;
  }
  const std::optional<Role> role = knownRole(role_name);
  if (!role) {
    spdlog::debug("ignoring the status of a participant with role '{}'", role_name);
    return;
  }
  if (role->identity != identity) {
    rejections_.reject(topic, {Rejection::kNotPermitted, "a claim to be the " + role_name + " on the " + identity +
                                                             "'s status topic"});
    return;
  }
  auto peer = std::find_if(peers_.begin(), peers_.end(),
                           [&](const Peer& p) { return p.sender.sameParticipant(received.sender); });
  const auto now = Clock::now();
  const std::size_t holder = peer == peers_.end() ? holderOf(*role, role_name) : peers_.size();
  const int incarnation = status.incarnation();
  const auto silence = [&](const Peer& p) { return std::chrono::duration<double>(now - p.last_heard).count(); };
  if (holder < peers_.size() && peers_[holder].state != ugv_msgs::DONE) {
    Peer& old = peers_[holder];
    if (incarnation > old.incarnation && now - old.last_heard > kRestartSilence) {
      rebind(holder, received, fmt::format("the {} restarted: incarnation {} takes over from incarnation {} (silent "
                                            "for {:.1f} s)", role_name, incarnation, old.incarnation, silence(old)));
      peer = peers_.begin() + static_cast<std::ptrdiff_t>(holder);
    } else if (incarnation > old.incarnation && !contested_) {
      // Heard while the bound one may still be alive: a restart if it stays
      // silent, a second claimant if it speaks again.
      if (!old.successor) old.successor = Peer::Successor{received.sender, incarnation, now};
      return;
    } else if (options_.rebind_lost && isLost(old, now)) {
      rebind(holder, received, fmt::format("a new {} takes over from the lost one (silent for {:.1f} s)", role_name,
                                            silence(old)));
      peer = peers_.begin() + static_cast<std::ptrdiff_t>(holder);
    }
  }
  if (peer != peers_.end() && peer->successor && now - peer->successor->first_heard > kHeartbeatPeriod / 4) {
    // The bound peer speaks after its successor was heard: both are alive.
    if (!contested_) {
      contested_ = fmt::format("a second participant claims to be the {} (incarnation {}) while the one bound "
                               "(incarnation {}) is alive", peer->role, peer->successor->incarnation, peer->incarnation);
      spdlog::error("role contested: {}; only --secure authenticates who is who", *contested_);
    }
    peer->successor.reset();
  }
  if (peer == peers_.end()) {
    for (Duty duty : role->duties) {
      if (covers(self_, duty) || bound_.count(duty) != 0) {
        refuseClaim(topic, duty, "a second participant claims to be the " + std::string(toString(duty)));
        return;
      }
    }
    peers_.push_back(Peer{role_name, received.sender, HeaderValidator(run_id_), ugv_msgs::STARTING, Clock::now()});
    for (Duty duty : role->duties) bound_[duty] = peers_.size() - 1;
    spdlog::info("found the {}", role_name);
    answer_ = true;
    peer = std::prev(peers_.end());
  } else if (peer->role != role_name) {
    refuseClaim(topic, role->duties.front(), "the " + peer->role + " now claims to be a " + role_name);
    return;
  }
  if (peer->validator.check(status.header()) != HeaderVerdict::kOk) {
    rejections_.reject(topic, {Rejection::kReplay, "status of the " + peer->role + " with sequence number " +
                                                       std::to_string(status.header().sequence_number())});
    return;
  }
  peer->state = status.state();
  peer->start_epoch_ns = status.start_epoch_ns();
  peer->incarnation = status.incarnation();
  peer->bound_incarnations.assign(status.bound_incarnations().begin(), status.bound_incarnations().end());
  updateBound();
  if (peer->one_way_ms.size() < kOneWaySamples) {
    peer->one_way_ms.push_back(static_cast<double>(received.received_ns - status.header().sender_stamp_ns()) * 1e-6);
  }
  peer->last_heard = Clock::now();
}

std::size_t PeerSet::holderOf(const Role& role, const std::string& role_name) const {
  if (role.duties.empty()) return peers_.size();
  const auto it = bound_.find(role.duties.front());
  if (it == bound_.end() || peers_[it->second].role != role_name) return peers_.size();
  return it->second;
}

void PeerSet::rebind(std::size_t holder, const Received<ugv_msgs::PeerStatus>& status, const std::string& why) {
  spdlog::warn("{}", why);
  answer_ = true;
  peers_[holder] = Peer{peers_[holder].role, status.sender, HeaderValidator(run_id_), ugv_msgs::STARTING, Clock::now()};
  for (const auto& [duty, index] : bound_) {
    if (index == holder) rebound_.push_back(duty);
  }
}

void PeerSet::noteForeignRun(const ugv_msgs::PeerStatus& status, const std::string& role_name) {
  if (status.config_digests().empty() || !knownRole(role_name) || foreign_runs_.count(role_name) != 0) return;
  ConfigDigests theirs;
  for (const ugv_msgs::ConfigKeyDigest& entry : status.config_digests()) {
    theirs.push_back({entry.key().to_string(), entry.digest()});
  }
  foreign_runs_[role_name] =
      ForeignRun{fmt::format("{:016x}", status.header().run_id()), differingKeys(options_.digests, theirs)};
}

void PeerSet::updateBound() {
  std::vector<std::int32_t> bound(std::size(kAllDuties), 0);
  for (const auto& [duty, index] : bound_) bound[static_cast<std::size_t>(duty)] = peers_[index].incarnation;
  const std::lock_guard<std::mutex> lock(publish_mutex_);
  bound_incarnations_ = std::move(bound);
}

std::vector<std::string> PeerSet::boundRoles() const {
  std::vector<std::string> roles;
  for (const Peer& peer : peers_) roles.push_back(peer.role);
  return roles;
}

bool PeerSet::boundByAll() const {
  for (const Peer& peer : peers_) {
    for (Duty duty : self_.duties) {
      const auto index = static_cast<std::size_t>(duty);
      if (index >= peer.bound_incarnations.size() || peer.bound_incarnations[index] != options_.incarnation) return false;
    }
  }
  return true;
}

std::vector<Duty> PeerSet::takeRebound() {
  std::vector<Duty> rebound;
  rebound.swap(rebound_);
  return rebound;
}

int PeerSet::incarnationOf(Duty duty) const {
  const Peer* peer = peerFor(duty);
  return peer == nullptr ? 0 : peer->incarnation;
}

std::chrono::steady_clock::duration PeerSet::takeOwnStall() {
  const Clock::duration stall = own_stall_;
  own_stall_ = Clock::duration::zero();
  return stall;
}

std::int64_t PeerSet::startEpochNs() const {
  const Peer* plant = peerFor(Duty::kSensor);
  return plant == nullptr ? 0 : plant->start_epoch_ns;
}

bool PeerSet::isLost(const Peer& peer, Clock::time_point now) const {
  return peer.state != ugv_msgs::DONE && now - peer.last_heard > options_.silence_limit;
}

const PeerSet::Peer* PeerSet::peerFor(Duty duty) const {
  const auto it = bound_.find(duty);
  return it == bound_.end() ? nullptr : &peers_[it->second];
}

std::vector<std::string> PeerSet::notReady() const {
  std::vector<std::string> missing;
  std::vector<const Peer*> starting;
  for (Duty duty : kAllDuties) {
    if (covers(self_, duty)) continue;
    const Peer* peer = peerFor(duty);
    if (peer == nullptr) {
      missing.push_back(std::string(toString(duty)) + " (no status heard)");
    } else if (peer->state == ugv_msgs::STARTING &&
               std::find(starting.begin(), starting.end(), peer) == starting.end()) {
      starting.push_back(peer);
      missing.push_back(peer->role + " (started, its endpoints are not all matched yet)");
    }
  }
  return missing;
}

std::optional<std::string> PeerSet::runningPeer() const {
  for (const Peer& peer : peers_) {
    if (peer.state == ugv_msgs::RUNNING || peer.state == ugv_msgs::DONE) return peer.role;
  }
  return std::nullopt;
}

std::optional<std::string> PeerSet::lostPeer() {
  const auto now = Clock::now();
  absorbOwnStall(now);  // a freeze since the last poll() is not the peers' silence either
  for (const Peer& peer : peers_) {
    const auto silence = std::chrono::duration<double>(now - peer.last_heard).count();
    if (isLost(peer, now)) return fmt::format("{} (silent for {:.1f} s)", peer.role, silence);
  }
  return std::nullopt;
}

std::vector<std::string> PeerSet::newlyLost() {
  const auto now = Clock::now();
  absorbOwnStall(now);
  std::vector<std::string> lost;
  for (Peer& peer : peers_) {
    if (peer.reported_lost || !isLost(peer, now)) continue;
    peer.reported_lost = true;
    lost.push_back(fmt::format("{} (silent for {:.1f} s)", peer.role,
                               std::chrono::duration<double>(now - peer.last_heard).count()));
  }
  return lost;
}

std::map<Duty, double> PeerSet::oneWayMs() const {
  std::map<Duty, double> medians;
  for (const auto& [duty, index] : bound_) {
    std::vector<double> samples = peers_[index].one_way_ms;
    if (samples.empty()) continue;
    std::nth_element(samples.begin(), samples.begin() + samples.size() / 2, samples.end());
    medians[duty] = samples[samples.size() / 2];
  }
  return medians;
}

const SenderId* PeerSet::participantOf(Duty duty) const {
  const Peer* peer = peerFor(duty);
  return peer == nullptr ? nullptr : &peer->sender;
}

bool PeerSet::isFrom(Duty duty, const SenderId& sender) const {
  const Peer* peer = peerFor(duty);
  return peer != nullptr && peer->sender.sameParticipant(sender);
}

}  // namespace ugv
