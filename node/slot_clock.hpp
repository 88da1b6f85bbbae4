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
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "common/types.hpp"

namespace ugv {

/// The real-time schedule inside slot k, in fractions of Ts from its start.
/// It is laid out for the vehicle / ground-station layout (plant and
/// actuator on the vehicle, channel and controller on the ground station):
/// two network crossings per slot (sensor -> channel, channel -> actuator),
/// the solve between them, and the actuator-to-plant hop local, so the
/// plant itself never waits on the network:
///
///   0    the plant publishes its sensor packet      --- network --->
///   0.4  the channel forwards the S->C frame by now, with or without the
///        slot's sensor packet
///   0.44 the controller starts solving as soon as the frame is in, at the
///        latest now (the local hop from the channel gets 0.04: a frame
///        sent at 0.4 because the network lost the sensor packet still
///        brings the packets the emulator delayed to this slot in time)
///   0.68 the plan ends, however late the frame came (a solve that starts
///        at 0.44 still has 2.4 ms; most frames are in by 0.25)
///   0.7  the controller has published             --- network --->
///   0.9  the actuator has applied its freshest sequence and published the
///        input: as soon as the C->A frame of k is in, at the latest now
///   1    the plant steps with the input of k (local hop), or stops
///
/// With Ts = 10 ms that leaves 4 ms for the sensor packet's crossing (and
/// 0.4 ms for its frame's local hop), 2 ms for the C->A path after a solve
/// that used all it had, and for the local hop the rest of the slot after
/// the frame's arrival, at least 1 ms.
/// Why these splits (measured over 2 ms and 5 % loss each way, 2-core host,
/// docs/distributed.md): the sensor packet's crossing has a p99 of
/// 2.2-2.5 ms but a maximum of 2.8-4.8 ms a run (a wait of 0.31 missed up to
/// 0.3 % of the slots, 0.28 up to 1 %); the frame's local hop took up to
/// 0.58 ms (0.02 held 5 % of the frames sent at the wait's end a slot); the
/// solve's p99 is 1.2-2.1 ms. The plan's end is a point of the slot, not a
/// budget from the frame's arrival: the frames that come late (the ones the
/// wait is long for) are few, and the solve of an early one keeps its time.
/// The channel waits this long for the slot's sensor packet:
inline constexpr double kSensorWait = 0.4;
/// The controller waits this long for the slot's S->C frame:
inline constexpr double kFrameWait = 0.44;
/// The controller's plan ends by here (Controller::setSlotDeadline); the
/// 0.02 Ts after it build and publish the packet.
inline constexpr double kPlanDeadline = 0.68;
/// The controller's deadline: its packet of k published by then.
inline constexpr double kControlDeadline = 0.7;
/// The actuator applies its freshest sequence by here, when the C->A frame
/// of k has not come; frames arriving later count for k+1.
inline constexpr double kActuationPoint = 0.9;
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

/// Latencies per hop, deadline misses and what the network did to the
/// packets of one real-time process.
class RealtimeFigures {
 public:
  void addLatency(const std::string& hop, std::int64_t sent_ns, std::int64_t received_ns);
  /// Slot k missed `deadline` (e.g. "s2c" and "c2a" in one channel process).
  /// A slot counts once for the process however many of its deadlines it
  /// missed, so the process's fraction is a fraction of its slots.
  void countMiss(Slot k, const std::string& deadline);
  /// The network lost `packets` packets on `hop`.
  void countNetworkDropped(const std::string& hop, long packets) { network_dropped_[hop] += packets; }
  /// A packet on `hop` was sent in time for its slot and arrived after the
  /// receiver's point for it (it counts for a later slot).
  void countNetworkLate(const std::string& hop) { ++network_late_[hop]; }
  /// A packet on `hop` entered a later slot than its own, whatever made it
  /// late (the network, its sender or this receiver); network-late ones
  /// are among them.
  void countLate(const std::string& hop) { ++late_[hop]; }
  /// The link budget of `path` (link_budget.hpp), measured at start-up.
  void setLinkBudget(const std::string& path, double need_ms, double allowed_ms) {
    link_budget_ms_[path] = {need_ms, allowed_ms};
  }
  /// How many slots of [first, end) missed a deadline.
  long missedSlots(Slot first, Slot end) const;
  /// The slots of [first, end) that missed a deadline, in order (what a
  /// miss is laid beside: the host's stalls, deploy/experiments/host_probe.py).
  std::vector<Slot> missedSlotList(Slot first, Slot end) const;
  /// Over the slots [first, end): "deadline_misses" (slots),
  /// "deadline_miss_fraction" (of end - first, so at most 1),
  /// "<deadline>_deadline_misses" per deadline; per hop
  /// "<hop>_latency_ms_{median,p99,max}", "<hop>_samples",
  /// "<hop>_network_dropped", "<hop>_network_late" and "<hop>_late"; per path judged
  /// "link_budget_<path>_ms" and "link_budget_<path>_allowed_ms".
  std::map<std::string, double> summary(Slot first, Slot end) const;

 private:
  std::map<std::string, std::vector<double>> latency_ms_;
  std::set<Slot> missed_slots_;
  std::map<std::string, long> misses_;
  std::map<std::string, long> network_dropped_;
  std::map<std::string, long> network_late_;
  std::map<std::string, long> late_;
  std::map<std::string, std::pair<double, double>> link_budget_ms_;  ///< need, allowed
};

}  // namespace ugv
