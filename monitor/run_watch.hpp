// What a passive observer learns about a distributed run from its topics:
// each role's participant, state and slot (from PeerStatus), each topic's
// rate and age (TopicRate), the run's slot and run id (packet headers) and,
// given the scenario's reference, the live tracking error: the distance
// between the position of the latest beacon reading and the reference at
// that reading's slot, averaged over the readings of the last second (the
// reading is noisy, sigma_r = 0.1 m in the paper, so this is an indication,
// not the run's metric).
//
// A plain calculation: the caller feeds what it receives with arrival times
// (ns, any monotonic clock). Copyable.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/reference.hpp"
#include "common/types.hpp"
#include "monitor/topic_rate.hpp"

namespace ugv {

struct RoleView {
  std::string role;
  std::string participant;  ///< GUID prefix of its DDS participant, hex
  std::string state;        ///< STARTING, READY, RUNNING, DONE
  Slot slot = 0;            ///< the slot it last announced
  double age_s = 0.0;       ///< since its last announcement
};

struct TopicView {
  std::string topic;
  long samples = 0;
  std::optional<double> rate_hz;
  std::optional<double> age_s;
};

struct RunSnapshot {
  int domain = 0;
  double listened_s = 0.0;
  std::vector<RoleView> roles;  ///< by role name
  std::vector<TopicView> topics;  ///< in the order given to RunWatch
  std::optional<Slot> slot;       ///< highest slot in any header
  std::optional<std::uint64_t> run_id;
  std::optional<double> tracking_error_m;
  /// Anything at all was received.
  bool heard() const;
};

/// The snapshot as a few aligned lines of text.
std::string formatSnapshot(const RunSnapshot& snapshot);

class RunWatch {
 public:
  /// `topics` in display order; `reference` and `ts_s` (the scenario's)
  /// enable the tracking error.
  RunWatch(int domain, std::vector<std::string> topics, std::int64_t start_ns,
           std::optional<ReferenceTrajectory> reference = std::nullopt, double ts_s = 0.01);

  /// A PeerStatus of `role` from participant `participant`.
  void peerStatus(const std::string& role, const std::string& participant, const std::string& state, Slot slot,
                  std::int64_t now_ns);
  /// A sample on `topic` (one of the constructor's) with its header's slot and run id.
  void sample(const std::string& topic, Slot slot, std::uint64_t run_id, std::int64_t now_ns);
  /// A beacon reading of `slot` (SensorPacket).
  void reading(Slot slot, const RangeBearing& reading, std::int64_t now_ns);

  RunSnapshot snapshot(std::int64_t now_ns) const;

 private:
  struct Heard {
    RoleView view;
    std::int64_t at_ns = 0;
  };
  int domain_;
  std::int64_t start_ns_;
  std::vector<std::pair<std::string, TopicRate>> topics_;
  std::map<std::string, Heard> roles_;
  std::optional<Slot> slot_;
  std::optional<std::uint64_t> run_id_;
  std::optional<ReferenceTrajectory> reference_;
  double ts_s_;
  std::deque<std::pair<std::int64_t, double>> errors_;  ///< (arrival, error) of the last second
};

}  // namespace ugv
