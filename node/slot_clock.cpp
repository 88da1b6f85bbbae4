#include "node/slot_clock.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <iterator>

namespace ugv {

namespace {

/// Nearest-rank quantile of sorted values.
double quantile(const std::vector<double>& sorted, double q) {
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::min(sorted.size() - 1, rank == 0 ? 0 : rank - 1)];
}

}  // namespace

SlotClock::SlotClock(std::int64_t epoch_ns, double ts_s)
    : epoch_ns_(epoch_ns), ts_ns_(static_cast<std::int64_t>(std::llround(ts_s * 1e9))) {}

std::int64_t SlotClock::at(Slot k, double fraction) const {
  return epoch_ns_ + k * ts_ns_ + static_cast<std::int64_t>(std::llround(fraction * static_cast<double>(ts_ns_)));
}

Slot SlotClock::slotAt(std::int64_t ns) const {
  const std::int64_t since = ns - epoch_ns_;
  return since >= 0 ? since / ts_ns_ : -((-since + ts_ns_ - 1) / ts_ns_);
}

void SlotClock::sleepUntil(std::int64_t ns) {
  timespec when{};
  when.tv_sec = static_cast<time_t>(ns / 1000000000);
  when.tv_nsec = static_cast<long>(ns % 1000000000);
  clock_nanosleep(CLOCK_REALTIME, TIMER_ABSTIME, &when, nullptr);  // EINTR: the caller checks for a stop
}

void RealtimeFigures::addLatency(const std::string& hop, std::int64_t sent_ns, std::int64_t received_ns) {
  latency_ms_[hop].push_back(static_cast<double>(received_ns - sent_ns) * 1e-6);
}

void RealtimeFigures::countMiss(Slot k, const std::string& deadline) {
  ++misses_[deadline];
  missed_slots_.insert(k);
}

long RealtimeFigures::missedSlots(Slot first, Slot end) const {
  return std::distance(missed_slots_.lower_bound(first), missed_slots_.lower_bound(end));
}

std::vector<Slot> RealtimeFigures::missedSlotList(Slot first, Slot end) const {
  return {missed_slots_.lower_bound(first), missed_slots_.lower_bound(end)};
}

std::map<std::string, double> RealtimeFigures::summary(Slot first, Slot end) const {
  std::map<std::string, double> out;
  const long missed = missedSlots(first, end);
  out["deadline_misses"] = static_cast<double>(missed);
  out["deadline_miss_fraction"] = end > first ? static_cast<double>(missed) / static_cast<double>(end - first) : 0.0;
  for (const auto& [deadline, count] : misses_) out[deadline + "_deadline_misses"] = static_cast<double>(count);
  for (const auto& [hop, values] : latency_ms_) {
    if (values.empty()) continue;
    std::vector<double> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    out[hop + "_latency_ms_median"] = quantile(sorted, 0.5);
    out[hop + "_latency_ms_p99"] = quantile(sorted, 0.99);
    out[hop + "_latency_ms_max"] = sorted.back();
    out[hop + "_samples"] = static_cast<double>(sorted.size());
    out[hop + "_network_dropped"] = 0.0;
    out[hop + "_network_late"] = 0.0;
    out[hop + "_late"] = 0.0;
  }
  for (const auto& [hop, count] : network_dropped_) out[hop + "_network_dropped"] = static_cast<double>(count);
  for (const auto& [hop, count] : network_late_) out[hop + "_network_late"] = static_cast<double>(count);
  for (const auto& [hop, count] : late_) out[hop + "_late"] = static_cast<double>(count);
  for (const auto& [path, budget] : link_budget_ms_) {
    out["link_budget_" + path + "_ms"] = budget.first;
    out["link_budget_" + path + "_allowed_ms"] = budget.second;
  }
  return out;
}

}  // namespace ugv
