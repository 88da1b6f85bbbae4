#include "node/stop_signal.hpp"

#include <csignal>

namespace ugv {
namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

void recordSignal(int signal_number) { g_stop_signal = signal_number; }

}  // namespace

void installStopHandlers() {
  std::signal(SIGINT, recordSignal);
  std::signal(SIGTERM, recordSignal);
}

int stopSignal() { return g_stop_signal; }

}  // namespace ugv
