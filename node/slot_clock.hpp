// Real-time mode: slot k starts at epoch + k * Ts on CLOCK_REALTIME, the
// epoch being the one the plant announces (PeerStatus::start_epoch_ns). On
// one host every process reads the same clock; across hosts the clocks must
// be synchronised (PTP, chrony) or the slots of the processes drift apart.
//
// Also the figures a real-time process reports: per-hop latencies (receive
// time minus the sender's header stamp, both system clock) and deadline
// misses.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/types.hpp"

namespace ugv {

/// The real-time schedule inside slot k, in fractions of Ts from its start
/// (where the plant publishes its sensor packet; it steps at the end, 1).
/// The channel and the controller wait this long for the slot's packet:
inline constexpr double kSensorWait = 0.3;
/// The MPC's wall-clock budget (SlsqpOptions::max_time_ms), unless set.
inline constexpr double kSolveBudget = 0.6;
/// The actuator applies its freshest sequence here; later ones count for k+1.
inline constexpr double kActuationPoint = 0.8;
/// A packet reaching the channel up to this many slots after its own slot
/// still enters the link (at the slot it arrived in); frames accept packets
/// this much older than the link's delay window.
inline constexpr Slot kMaxLateSlots = 10;

class SlotClock {
 public:
  SlotClock(std::int64_t epoch_ns, double ts_s);

  std::int64_t epochNs() const { return epoch_ns_; }
  /// System-clock ns at `fraction` of slot k (0 = its start, 1 = its end).
  std::int64_t at(Slot k, double fraction = 0.0) const;
  /// The slot under way at `ns` (negative before the epoch).
  Slot slotAt(std::int64_t ns) const;
  /// Sleeps until `ns` (clock_nanosleep, TIMER_ABSTIME); returns early on a
  /// signal, so the caller can check for a stop.
  static void sleepUntil(std::int64_t ns);

 private:
  std::int64_t epoch_ns_;
  std::int64_t ts_ns_;
};

/// Latencies per hop and deadline misses of one real-time process.
class RealtimeFigures {
 public:
  void addLatency(const std::string& hop, std::int64_t sent_ns, std::int64_t received_ns);
  void countMiss() { ++misses_; }
  /// "deadline_misses", "deadline_miss_fraction" (of `slots`), and per hop
  /// "<hop>_latency_ms_{median,p99,max}" and "<hop>_samples".
  std::map<std::string, double> summary(long slots) const;

 private:
  std::map<std::string, std::vector<double>> latency_ms_;
  long misses_ = 0;
};

}  // namespace ugv
