// The wall-clock deadline of one plan, for real-time mode only.
//
// SlsqpOptions::max_time_ms caps the whole MpcPlanner::plan call, not one
// solver pass: the planner makes one Deadline when the plan starts, and
// every stage after it (the solver's first pass, then its polish pass) gets
// only what is left. Lock-step leaves max_time_ms at 0, which makes no
// deadline: no clock is read, and the result depends on nothing but the
// inputs.
#pragma once

#include <chrono>
#include <limits>
#include <optional>

namespace ugv {

class Deadline {
 public:
  using Clock = std::chrono::steady_clock;

  /// No deadline: never expires, reads no clock.
  Deadline() = default;
  /// `ms` from now; `ms` <= 0 makes none (as max_time_ms = 0).
  static Deadline in(double ms) {
    if (!(ms > 0.0)) return Deadline();
    return at(Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(ms)));
  }
  /// At `t` (one in the past is already expired).
  static Deadline at(Clock::time_point t) {
    Deadline d;
    d.at_ = t;
    return d;
  }

  bool isSet() const { return at_.has_value(); }
  /// Milliseconds left, <= 0 once expired; infinite when there is none.
  double remainingMs() const {
    if (!at_) return std::numeric_limits<double>::infinity();
    return std::chrono::duration<double, std::milli>(*at_ - Clock::now()).count();
  }

 private:
  std::optional<Clock::time_point> at_;
};

}  // namespace ugv
