#include "monitor/topic_rate.hpp"

#include <stdexcept>

namespace ugv {

TopicRate::TopicRate(std::int64_t window_ns) : window_ns_(window_ns) {
  if (window_ns <= 0) throw std::invalid_argument("TopicRate window must be > 0");
}

void TopicRate::record(std::int64_t arrival_ns) {
  arrivals_.push_back(arrival_ns);
  ++samples_;
  while (!arrivals_.empty() && arrivals_.front() <= arrival_ns - window_ns_) arrivals_.pop_front();
}

std::optional<double> TopicRate::rateHz(std::int64_t now_ns) const {
  if (samples_ == 0) return std::nullopt;
  std::int64_t first = 0, last = 0;
  long inside = 0;
  for (std::int64_t t : arrivals_) {
    if (t <= now_ns - window_ns_ || t > now_ns) continue;
    if (inside++ == 0) first = t;
    last = t;
  }
  if (inside < 2 || last == first) return 0.0;
  return static_cast<double>(inside - 1) * 1e9 / static_cast<double>(last - first);
}

std::optional<double> TopicRate::ageS(std::int64_t now_ns) const {
  if (samples_ == 0) return std::nullopt;
  return static_cast<double>(now_ns - arrivals_.back()) * 1e-9;
}

}  // namespace ugv
