#include "common/node/rejections.hpp"

#include <spdlog/spdlog.h>

namespace ugv {

const char* toString(Rejection why) {
  switch (why) {
    case Rejection::kWrongRun: return "wrong_run";
    case Rejection::kForeignSender: return "foreign_sender";
    case Rejection::kReplay: return "replay";
    case Rejection::kWrongSlot: return "wrong_slot";
    case Rejection::kBadLength: return "bad_length";
    case Rejection::kBadValue: return "bad_value";
  }
  return "unknown";
}

void RejectionLog::reject(const std::string& topic, const Finding& finding) {
  ++counts_[topic][toString(finding.why)];
  ++total_;
  const auto now = std::chrono::steady_clock::now();
  if (total_ > 1 && now - last_report_ < report_interval_) {
    ++unreported_;
    return;
  }
  spdlog::warn("rejected a packet on '{}' ({}): {}{}", topic, toString(finding.why), finding.detail,
               unreported_ > 0 ? fmt::format(" [and {} more since the last report]", unreported_) : "");
  unreported_ = 0;
  last_report_ = now;
}

}  // namespace ugv
