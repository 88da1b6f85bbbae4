#include "node/rejections.hpp"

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
    case Rejection::kNotPermitted: return "not_permitted";
  }
  return "unknown";
}

void RejectionLog::reject(const std::string& topic, const Finding& finding) {
  ++counts_[topic][toString(finding.why)];
  ++total_;
  Reports& reports = reports_[topic];
  const auto now = std::chrono::steady_clock::now();
  if (reports.last != std::chrono::steady_clock::time_point{} && now - reports.last < report_interval_) {
    ++reports.unreported;
    return;
  }
  spdlog::warn("rejected a packet on '{}' ({}): {}{}", topic, toString(finding.why), finding.detail,
               reports.unreported > 0 ? fmt::format(" [and {} more since the last report]", reports.unreported)
                                      : "");
  reports.unreported = 0;
  reports.last = now;
}

}  // namespace ugv
