// How long this whole process was frozen: SIGSTOP, a suspended VM, a host so
// overloaded that none of its threads ran. Every thread that runs regularly
// (the heartbeat thread every 0.2 s, the slot loop between waits) calls
// tick(); a gap between two ticks of any threads longer than the threshold
// is time in which nothing of the process ran. A busy slot loop alone is not
// a stall: the heartbeat thread still ticks.
//
// Peers use it so that a process that was itself frozen does not take the
// silence it could not hear for its peers' (node/peers.hpp), and says that
// it stalled instead (node/node.hpp). Thread-safe; plain steady-clock
// arithmetic, no DDS.
#pragma once

#include <chrono>
#include <mutex>

namespace ugv {

class StallDetector {
 public:
  using Clock = std::chrono::steady_clock;

  /// `threshold`: the shortest gap counted as a stall; it must exceed the
  /// longest regular pause of the ticking threads (the heartbeat period,
  /// plus scheduling delays).
  explicit StallDetector(Clock::duration threshold, Clock::time_point now = Clock::now())
      : threshold_(threshold), last_tick_(now) {}

  /// A thread of the process runs at `now`. Ticks may come from any thread
  /// and slightly out of order; an earlier `now` than the last is ignored.
  void tick(Clock::time_point now = Clock::now()) {
    const std::lock_guard<std::mutex> lock(mutex_);
    tickLocked(now);
  }

  /// The frozen time up to `now` found since the previous call (zero if
  /// none); resets it. It ticks at `now` first, under the same lock: a
  /// caller that ticked just before a freeze and asks after it still learns
  /// of the freeze, although no other thread has ticked since, and what it
  /// then judges at `now` (a peer's silence) is judged with the freeze known.
  Clock::duration takeFrozen(Clock::time_point now = Clock::now()) {
    const std::lock_guard<std::mutex> lock(mutex_);
    tickLocked(now);
    const Clock::duration frozen = frozen_;
    frozen_ = Clock::duration::zero();
    return frozen;
  }

 private:
  void tickLocked(Clock::time_point now) {
    if (now <= last_tick_) return;
    if (now - last_tick_ > threshold_) frozen_ += now - last_tick_;
    last_tick_ = now;
  }

  std::mutex mutex_;
  Clock::duration threshold_;
  Clock::time_point last_tick_;
  Clock::duration frozen_{0};
};

}  // namespace ugv
