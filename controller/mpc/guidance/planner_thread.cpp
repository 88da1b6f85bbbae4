#include "controller/mpc/guidance/planner_thread.hpp"

#include <pthread.h>
#include <sched.h>

#include <spdlog/spdlog.h>

namespace ugv {

void runAtOrdinaryPriority(const std::function<void()>& work) {
  int policy = SCHED_OTHER;
  sched_param param{};
  if (pthread_getschedparam(pthread_self(), &policy, &param) == 0 && policy != SCHED_OTHER) {
    const sched_param ordinary{};
    if (const int error = pthread_setschedparam(pthread_self(), SCHED_OTHER, &ordinary)) {
      spdlog::warn("planner thread: cannot leave real-time priority (error {}); it may delay slots", error);
    }
  }
  work();
}

}  // namespace ugv
