#include "sim/core/progress_line.hpp"

#include <unistd.h>

namespace ugv {

ProgressLine::ProgressLine(std::FILE* stream, std::string label, long total)
    : stream_(stream), label_(std::move(label)), total_(total > 0 ? total : 1),
      enabled_(::isatty(::fileno(stream)) == 1), start_(Clock::now()), next_draw_(start_) {}

void ProgressLine::update(long done) {
  if (!enabled_) return;
  const Clock::time_point now = Clock::now();
  if (now < next_draw_ && done < total_) return;
  next_draw_ = now + std::chrono::milliseconds(200);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double fraction = static_cast<double>(done) / static_cast<double>(total_);
  const double left = fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  std::fprintf(stream_, "\r%s: slot %ld/%ld (%3.0f %%), %.0f s elapsed, ~%.0f s left\033[K", label_.c_str(), done,
               total_, 100.0 * fraction, elapsed, left);
  std::fflush(stream_);
  drawn_ = true;
}

void ProgressLine::finish() {
  if (!drawn_) return;
  std::fprintf(stream_, "\r\033[K");
  std::fflush(stream_);
  drawn_ = false;
}

}  // namespace ugv
