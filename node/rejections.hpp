// Why a received packet was refused, and the per-process tally of refusals.
//
// Every refusal is counted per topic and reason (the counts go to the
// process's stats file and from there into the `dds:` section of
// metrics.yaml) and logged as a warning, at most once per topic and
// `report_interval`; the next report says how many were not logged since.
#pragma once

#include <chrono>
#include <map>
#include <string>

namespace ugv {

enum class Rejection {
  kWrongRun,       ///< header.run_id is another run's
  kForeignSender,  ///< not written by the peer that serves the producing role
  kReplay,         ///< sequence number not above the sender's last one
  kWrongSlot,      ///< slot outside the window expected now
  kBadLength,      ///< a sequence with the wrong number of elements
  kBadValue,       ///< a non-finite or out-of-range value
  kNotPermitted    ///< a role claimed on another identity's status topic
};

/// snake_case name, as in the stats files and metrics.yaml.
const char* toString(Rejection why);

/// A refusal and what exactly was wrong, for the log.
struct Finding {
  Rejection why;
  std::string detail;
};

/// Single-threaded: used by the process's slot loop only.
class RejectionLog {
 public:
  using Counts = std::map<std::string, std::map<std::string, long>>;  ///< topic -> reason -> count

  explicit RejectionLog(std::chrono::milliseconds report_interval = std::chrono::seconds(1))
      : report_interval_(report_interval) {}

  void reject(const std::string& topic, const Finding& finding);

  long total() const { return total_; }
  const Counts& counts() const { return counts_; }

 private:
  std::chrono::milliseconds report_interval_;
  struct Reports {
    std::chrono::steady_clock::time_point last{};
    long unreported = 0;
  };
  Counts counts_;
  long total_ = 0;
  std::map<std::string, Reports> reports_;  ///< per topic
};

}  // namespace ugv
