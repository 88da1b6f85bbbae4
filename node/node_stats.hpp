// <role>.stats.yaml: what a distributed process reports about its run when it
// ends, however it ends: its exit status and why, the slots it finished, the
// packets it refused (topic -> reason -> count) and its role's own counters.
// It is written at start too (exit_code kNoFinalReport), so a process killed
// with SIGKILL leaves one that says so. Incarnation n > 1 of a role (a
// restart, node/incarnation.hpp) writes <role>.<n>.stats.yaml.
// ugv_merge collects these into the `dds:` (and `realtime:`) sections of
// metrics.yaml.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/types.hpp"
#include "node/rejections.hpp"

namespace ugv {

/// exit_code of a stats file written at start and never finished: the
/// process was killed (SIGKILL, a crash) or is still running.
inline constexpr int kNoFinalReport = -1;

struct NodeStats {
  std::string role;
  int incarnation = 1;   ///< node/incarnation.hpp
  long first_slot = 0;   ///< the slot it started at (> 0: joined a run under way)
  std::string run_id;  ///< hex, as runIdText()
  int exit_code = 0;
  std::string outcome;
  long slots = 0;  ///< slots finished (rows in the process's parts)
  RejectionLog::Counts rejected;
  std::map<std::string, long> counters;
  /// Ran with DDS-Security (--secure).
  bool secure = false;
  /// A second participant claimed a bound role, or this process's own
  /// (PeerSet::contested()).
  bool role_contested = false;
  /// Real-time figures (slot_clock.hpp: RealtimeFigures::summary); empty in lock-step.
  std::map<std::string, double> figures;
  /// Real time: the run's epoch (system-clock ns of slot 0's start), so
  /// that a slot can be laid beside what else the host recorded; 0 in
  /// lock-step.
  std::int64_t epoch_ns = 0;
  /// Real time: the slots of this incarnation that missed a deadline, in
  /// order (RealtimeFigures::missedSlotList).
  std::vector<Slot> missed_slots;
};

/// "<role>.stats.yaml" (incarnation 1).
std::string statsFileName(const std::string& role);
/// The name under which ugv_merge reports `stats`: the role, or
/// "<role>.<n>" for incarnation n > 1.
std::string processName(const NodeStats& stats);
/// Writes `directory`/incarnationFile(statsFileName(stats.role),
/// stats.incarnation); throws std::runtime_error.
void writeNodeStats(const std::string& directory, const NodeStats& stats);
/// Reads a stats file; throws std::runtime_error naming it if malformed.
NodeStats readNodeStats(const std::string& path);
/// Sum of all rejection counts.
long totalRejected(const NodeStats& stats);

}  // namespace ugv
