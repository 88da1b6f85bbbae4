#include "monitor/run_watch.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "common/beacon_model.hpp"

namespace ugv {

namespace {

constexpr std::int64_t kErrorWindowNs = 1'000'000'000;

std::string orDash(const std::optional<double>& value, const char* format) {
  return value ? fmt::format(format, *value) : std::string("-");
}

}  // namespace

bool RunSnapshot::heard() const {
  return !roles.empty() || std::any_of(topics.begin(), topics.end(), [](const TopicView& t) { return t.samples > 0; });
}

std::string formatSnapshot(const RunSnapshot& s) {
  std::string text = fmt::format("DDS domain {}, listened {:.1f} s; run {}; slot {}; tracking error {}\n", s.domain,
                                 s.listened_s, s.run_id ? fmt::format("{:016x}", *s.run_id) : "-",
                                 s.slot ? std::to_string(*s.slot) : "-",
                                 s.tracking_error_m ? fmt::format("{:.3f} m (beacon reading vs reference, last 1 s)",
                                                                  *s.tracking_error_m)
                                                    : "- (needs --config and sensor packets)");
  text += fmt::format("  {:<12} {:<26} {:<9} {:>8} {:>9}\n", "role", "participant", "state", "slot", "heard");
  for (const RoleView& r : s.roles) {
    text += fmt::format("  {:<12} {:<26} {:<9} {:>8} {:>7.2f} s\n", r.role, r.participant, r.state, r.slot, r.age_s);
  }
  text += fmt::format("  {:<24} {:>10} {:>10} {:>9}\n", "topic", "rate", "age", "samples");
  for (const TopicView& t : s.topics) {
    text += fmt::format("  {:<24} {:>7} Hz {:>8} s {:>9}\n", t.topic, orDash(t.rate_hz, "{:.1f}"),
                        orDash(t.age_s, "{:.2f}"), t.samples);
  }
  return text;
}

RunWatch::RunWatch(int domain, std::vector<std::string> topics, std::int64_t start_ns,
                   std::optional<ReferenceTrajectory> reference, double ts_s)
    : domain_(domain), start_ns_(start_ns), reference_(std::move(reference)), ts_s_(ts_s) {
  for (std::string& topic : topics) topics_.emplace_back(std::move(topic), TopicRate());
}

void RunWatch::peerStatus(const std::string& role, const std::string& participant, const std::string& state,
                          Slot slot, std::int64_t now_ns) {
  roles_[role] = Heard{RoleView{role, participant, state, slot, 0.0}, now_ns};
}

void RunWatch::sample(const std::string& topic, Slot slot, std::uint64_t run_id, std::int64_t now_ns) {
  for (auto& [name, rate] : topics_) {
    if (name == topic) rate.record(now_ns);
  }
  slot_ = slot_ ? std::max(*slot_, slot) : slot;
  run_id_ = run_id;
}

void RunWatch::reading(Slot slot, const RangeBearing& reading, std::int64_t now_ns) {
  if (!reference_) return;
  const Pose measured = poseFromRangeBearing(reading, 0.0);
  const Pose desired = reference_->poseAt(static_cast<double>(slot) * ts_s_);
  errors_.emplace_back(now_ns, std::hypot(measured.x - desired.x, measured.y - desired.y));
  while (errors_.front().first <= now_ns - kErrorWindowNs) errors_.pop_front();
}

RunSnapshot RunWatch::snapshot(std::int64_t now_ns) const {
  RunSnapshot s;
  s.domain = domain_;
  s.listened_s = static_cast<double>(now_ns - start_ns_) * 1e-9;
  for (const auto& [role, heard] : roles_) {
    s.roles.push_back(heard.view);
    s.roles.back().age_s = static_cast<double>(now_ns - heard.at_ns) * 1e-9;
  }
  for (const auto& [name, rate] : topics_) s.topics.push_back(TopicView{name, rate.samples(), rate.rateHz(now_ns), rate.ageS(now_ns)});
  s.slot = slot_;
  s.run_id = run_id_;
  double sum = 0.0;
  long count = 0;
  for (const auto& [at, error] : errors_) {
    if (at <= now_ns - kErrorWindowNs) continue;
    sum += error;
    ++count;
  }
  if (count > 0) s.tracking_error_m = sum / static_cast<double>(count);
  return s;
}

}  // namespace ugv
