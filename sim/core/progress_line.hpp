// A progress line for long runs: "\r<label>: slot k/N (p %), t s elapsed,
// ~r s left", redrawn in place at most every 0.2 s and cleared at the end.
// It draws only when its stream is a terminal, so logs, pipes and tests see
// nothing of it.
//
// Wall clock only decides when to redraw; nothing it shows enters a result.
// Owns no resources; not copyable (one line per stream).
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace ugv {

class ProgressLine {
 public:
  /// `total` > 0 steps; `stream` is usually stderr.
  ProgressLine(std::FILE* stream, std::string label, long total);
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  ~ProgressLine() { finish(); }

  /// `done` steps are finished.
  void update(long done);
  /// Clears the line (idempotent).
  void finish();
  bool enabled() const { return enabled_; }

 private:
  using Clock = std::chrono::steady_clock;
  std::FILE* stream_;
  std::string label_;
  long total_;
  bool enabled_;
  bool drawn_ = false;
  Clock::time_point start_;
  Clock::time_point next_draw_;
};

}  // namespace ugv
