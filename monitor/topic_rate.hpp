// The rate and age of one stream of samples, as `ros2 topic hz` reports
// them: the rate is the mean frequency of the arrivals inside a sliding
// window ending now, (n - 1) / (last - first) for the n >= 2 arrivals in it;
// the age is the time since the last arrival. A stream that stopped shows
// rate 0 once its arrivals leave the window, and a growing age.
//
// Times are nanoseconds on any monotonic clock, given by the caller, so the
// class is a plain calculation (tested without a clock). A plain value.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>

namespace ugv {

class TopicRate {
 public:
  /// `window_ns` > 0: how far back the rate looks. Default 1 s.
  explicit TopicRate(std::int64_t window_ns = 1'000'000'000);

  /// One sample arrived at `arrival_ns` (not earlier than the previous one).
  void record(std::int64_t arrival_ns);

  /// Samples recorded in all.
  long samples() const { return samples_; }
  /// Mean arrival frequency in the window ending at `now_ns`, Hz; 0 with
  /// fewer than two arrivals in it; nullopt if nothing ever arrived.
  std::optional<double> rateHz(std::int64_t now_ns) const;
  /// Seconds since the last arrival; nullopt if nothing ever arrived.
  std::optional<double> ageS(std::int64_t now_ns) const;

 private:
  std::int64_t window_ns_;
  std::deque<std::int64_t> arrivals_;  ///< the ones that may still be in a window
  long samples_ = 0;
};

}  // namespace ugv
