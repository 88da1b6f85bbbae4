// What ugv_merge concludes from the real-time figures of a run's processes
// (their <role>.stats.yaml, RealtimeFigures::summary): what the network did
// on each emulated link, and whether the run was degraded.
#pragma once

#include <string>
#include <vector>

#include "node/node_stats.hpp"
#include "node/part_history.hpp"
#include "node/peers.hpp"

namespace ugv {

/// What the real network did to one link's packets: the sums over its two
/// DDS hops (S->C: sensor_to_channel and channel_to_controller; C->A:
/// controller_to_channel and channel_to_actuator) of the receivers'
/// "<hop>_network_dropped" and "<hop>_network_late".
struct LinkNetwork {
  long dropped = 0;
  long late = 0;
};

/// The link whose packets `producer` sends first: kSensor for S->C,
/// kController for C->A.
LinkNetwork linkNetwork(const std::vector<NodeStats>& stats, Duty producer);

struct RealtimeVerdict {
  bool degraded = false;
  /// Empty unless degraded: each process over the threshold and its
  /// fraction, then each part with slots it has no row for.
  std::string reason;
};

/// The slots of the run a part (sensor, controller, ...) has no row for:
/// its process joined late, or was down.
struct PartAbsence {
  std::string part;
  SlotRanges slots;
};

/// Degraded when a process missed more than `max_miss_fraction` of its slots
/// (run.max_deadline_miss_fraction), or when a part has no row for some slot
/// of the run (a process that joined late, or crashed and rejoined: the
/// vehicle went without it, so the run is not what its configuration
/// describes, however well it ended).
RealtimeVerdict judgeRealtime(const std::vector<NodeStats>& stats, double max_miss_fraction,
                              const std::vector<PartAbsence>& absences = {});

}  // namespace ugv
