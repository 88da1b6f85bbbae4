// The planner thread's adoption rule, with work whose finish the test
// controls (it blocks on a latch the test opens): a plan asked for at slot k
// is never taken before k + latency_slots, even when it is ready; lock-step
// takes it exactly then, waiting for it; real time takes it then if it is
// ready, else at the first slot after it is, marked late.
#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <thread>

#include "controller/mpc/guidance/planner_thread.hpp"

namespace ugv {
namespace {

// Work that returns `value` once the test opens its latch.
struct Latched {
  std::promise<void> open;
  std::shared_future<void> opened = open.get_future().share();
  std::atomic<bool> started{false};

  std::function<int()> work(int value) {
    return [this, value] {
      started = true;
      opened.wait();
      return value;
    };
  }
};

// Spins until the outstanding work has finished (no wall-clock bound).
void spinUntilReady(const PlannerThread<int>& thread) {
  while (!thread.ready()) std::this_thread::yield();
}

TEST(PlannerThread, AReadyPlanIsTakenAtItsDueSlotNeverSooner) {
  for (const bool wait : {true, false}) {
    PlannerThread<int> thread(PlannerThreadOptions{5, wait});
    thread.ask(10, [] { return 42; });
    spinUntilReady(thread);
    for (Slot k = 10; k < 15; ++k) EXPECT_FALSE(thread.take(k).has_value()) << "slot " << k << " wait " << wait;
    EXPECT_TRUE(thread.busy());
    const auto taken = thread.take(15);
    ASSERT_TRUE(taken.has_value()) << "wait " << wait;
    EXPECT_EQ(taken->result, 42);
    EXPECT_EQ(taken->asked_at, 10);
    EXPECT_EQ(taken->due, 15);
    EXPECT_FALSE(taken->late);
    EXPECT_GE(taken->work_ms, 0.0);
    EXPECT_EQ(taken->wait_ms, 0.0);  // ready: nothing waited for it
    EXPECT_FALSE(thread.busy());
    EXPECT_FALSE(thread.take(16).has_value());
  }
}

TEST(PlannerThread, LockStepWaitsAtTheDueSlotForAPlanStillRunning) {
  Latched latch;
  PlannerThread<int> thread(PlannerThreadOptions{3, true});
  thread.ask(0, latch.work(7));
  for (Slot k = 0; k < 3; ++k) EXPECT_FALSE(thread.take(k).has_value());
  std::thread opener([&] {
    while (!latch.started) std::this_thread::yield();
    latch.open.set_value();
  });
  const auto taken = thread.take(3);  // blocks until the opener lets the work finish
  opener.join();
  ASSERT_TRUE(taken.has_value());
  EXPECT_EQ(taken->result, 7);
  EXPECT_FALSE(taken->late);
}

TEST(PlannerThread, RealTimeTakesALatePlanAtTheFirstSlotItIsReadyAndSaysSo) {
  Latched latch;
  PlannerThread<int> thread(PlannerThreadOptions{2, false});
  thread.ask(100, latch.work(9));
  // Not ready at its due slot 102, nor after: real time goes on without it.
  for (Slot k = 100; k <= 105; ++k) EXPECT_FALSE(thread.take(k).has_value()) << "slot " << k;
  EXPECT_TRUE(thread.busy());
  latch.open.set_value();
  spinUntilReady(thread);
  const auto taken = thread.take(106);
  ASSERT_TRUE(taken.has_value());
  EXPECT_EQ(taken->result, 9);
  EXPECT_EQ(taken->asked_at, 100);
  EXPECT_EQ(taken->due, 102);
  EXPECT_TRUE(taken->late);
  EXPECT_EQ(taken->wait_ms, 0.0);  // real time never waits
  EXPECT_FALSE(thread.busy());
}

TEST(PlannerThread, LatencyZeroTakesThePlanAtTheSlotThatAskedForIt) {
  PlannerThread<int> thread(PlannerThreadOptions{0, true});
  thread.ask(4, [] { return 1; });
  const auto taken = thread.take(4);
  ASSERT_TRUE(taken.has_value());
  EXPECT_EQ(taken->due, 4);
  EXPECT_FALSE(taken->late);
}

TEST(PlannerThread, ACopySharesTheOutstandingPlanAndTakesItByTheSameRule) {
  PlannerThread<int> thread(PlannerThreadOptions{2, true});
  thread.ask(0, [] { return 5; });
  PlannerThread<int> copy(thread);
  EXPECT_FALSE(copy.take(1).has_value());
  const auto a = thread.take(2), b = copy.take(2);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->result, b->result);
  EXPECT_EQ(a->work_ms, b->work_ms);
}

TEST(PlannerThread, OnePlanAtATime) {
  PlannerThread<int> thread(PlannerThreadOptions{1, true});
  thread.ask(0, [] { return 1; });
  EXPECT_THROW(thread.ask(0, [] { return 2; }), std::logic_error);
  EXPECT_THROW(PlannerThread<int>(PlannerThreadOptions{-1, true}), std::invalid_argument);
}

}  // namespace
}  // namespace ugv
