#include "node/realtime_summary.hpp"

#include <fmt/format.h>

namespace ugv {

namespace {

long figureSum(const std::vector<NodeStats>& stats, const std::string& name) {
  long sum = 0;
  for (const NodeStats& s : stats) {
    const auto it = s.figures.find(name);
    if (it != s.figures.end()) sum += static_cast<long>(it->second);
  }
  return sum;
}

}  // namespace

LinkNetwork linkNetwork(const std::vector<NodeStats>& stats, Duty producer) {
  const Duty relay = producer == Duty::kSensor ? Duty::kS2cLink : Duty::kC2aLink;
  LinkNetwork network;
  for (Duty hop_producer : {producer, relay}) {
    const std::string hop = hopFrom(hop_producer);
    network.dropped += figureSum(stats, hop + "_network_dropped");
    network.late += figureSum(stats, hop + "_network_late");
  }
  return network;
}

RealtimeVerdict judgeRealtime(const std::vector<NodeStats>& stats, double max_miss_fraction,
                              const std::vector<PartAbsence>& absences) {
  RealtimeVerdict verdict;
  for (const NodeStats& s : stats) {
    const auto it = s.figures.find("deadline_miss_fraction");
    if (it == s.figures.end() || it->second <= max_miss_fraction) continue;
    verdict.degraded = true;
    verdict.reason += fmt::format("{}{} missed {:.2f} % of its deadlines", verdict.reason.empty() ? "" : "; ",
                                  s.role, it->second * 100.0);
  }
  if (verdict.degraded) {
    verdict.reason += fmt::format(" (run.max_deadline_miss_fraction {:.2f} %)", max_miss_fraction * 100.0);
  }
  for (const PartAbsence& absence : absences) {
    if (absence.slots.empty()) continue;
    Slot total = 0;
    std::string ranges;
    for (const auto& [first, last] : absence.slots) {
      total += last - first + 1;
      ranges += fmt::format("{}{}..{}", ranges.empty() ? "" : ", ", first, last);
    }
    const bool late = absence.slots.front().first == 0;
    verdict.reason += fmt::format("{}{} has no rows for {} slots ({}{})", verdict.degraded ? "; " : "", absence.part,
                                  total, ranges, late ? ": it joined late" : "");
    verdict.degraded = true;
  }
  return verdict;
}

}  // namespace ugv
