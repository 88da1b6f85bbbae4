// The wall-clock deadline of one decision, for real-time mode only.
//
// Two caps make it, and the earlier one holds: the real-time controller's
// slot deadline (Controller::setSlotDeadline: the point of the slot by which
// its packet must be out, node/slot_clock.hpp), and
// SlsqpOptions::max_time_ms from the plan's start, if set. Either caps the
// whole MpcPlanner::plan call, not one solver pass: every stage (the
// solver's first pass, then its polish pass) gets only what is left.
// Lock-step sets neither, which makes no deadline: no clock is read, and the
// result depends on nothing but the inputs.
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
    return within(ms);
  }
  /// `ms` from now, already expired when `ms` <= 0 (a slot's point that has passed).
  static Deadline within(double ms) {
    return at(Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(ms)));
  }
  /// The earlier of two; one that is not set gives way to the other.
  static Deadline earliest(const Deadline& a, const Deadline& b) {
    if (!a.at_) return b;
    if (!b.at_) return a;
    return *a.at_ <= *b.at_ ? a : b;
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
