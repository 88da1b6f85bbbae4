// Planning beside the slot loop, adopted at a slot fixed by rule.
//
// Some guidance takes many slots to compute (the path guide's rollout and
// window solve: tenths of a second, a second on a loaded host). A
// PlannerThread runs such work on a thread of its own while the slots go on,
// and hands the result back at a slot that depends on the rule alone, never
// on when the thread happened to finish:
//
//   A plan asked for at slot k is due at slot k + latency_slots. It is never
//   taken before it is due, even when it is ready sooner.
//   - wait_for_plans (lock-step): it is taken exactly at its due slot; the
//     slot waits for the thread if it has not finished. So the slot at which
//     every plan is adopted, and the run, are a function of the inputs
//     alone, bit for bit, however fast the host.
//   - otherwise (real time, where a slot cannot wait): it is taken at its due
//     slot if it is ready by then, else at the first slot after it is ready,
//     and counted as late (Taken::late). A real-time run in which no plan
//     was late adopts every plan at the slot lock-step does.
//
// One plan at a time: ask() while one is outstanding is a programming error
// (std::logic_error). The work must own everything it reads (a snapshot of
// the slot that asked), so that what it computes depends on that slot's
// state alone.
//
// The thread runs at the host's ordinary scheduling (SCHED_OTHER) even when
// the slot loop that asked runs at real-time priority, so that planning
// never takes a core from a slot's deadline.
//
// Copyable: a copy shares the outstanding plan (its result is immutable) and
// takes it by the same rule. Destroying the last copy with a plan
// outstanding waits for the thread to finish it.
#pragma once

#include <chrono>
#include <functional>
#include <future>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "common/types.hpp"

namespace ugv {

struct PlannerThreadOptions {
  /// Slots from the slot that asks for a plan to the slot that adopts it.
  /// 0 adopts it at the slot that asked (which then waits for it in full).
  int latency_slots = 0;
  /// Lock-step: the due slot waits for the plan. Real time sets false: a
  /// plan not ready at its due slot is taken at the first slot it is, late.
  bool wait_for_plans = true;
};

/// Runs `work` with the calling thread demoted to SCHED_OTHER if it runs
/// at a real-time policy (planner_thread.cpp).
void runAtOrdinaryPriority(const std::function<void()>& work);

template <typename Result>
class PlannerThread {
 public:
  /// A plan handed back by take().
  struct Taken {
    Result result;
    Slot asked_at = 0;
    Slot due = 0;           ///< asked_at + latency_slots
    bool late = false;      ///< taken after its due slot (real time only)
    double work_ms = 0.0;   ///< the thread's wall time on it
    /// How long take() waited for it (lock-step, a plan not ready at its
    /// due slot); 0 in real time, which never waits.
    double wait_ms = 0.0;
  };

  explicit PlannerThread(const PlannerThreadOptions& options) : options_(options) {
    if (options.latency_slots < 0) throw std::invalid_argument("PlannerThread: latency_slots must be >= 0");
  }

  const PlannerThreadOptions& options() const { return options_; }
  /// A plan is outstanding: asked for and not yet taken.
  bool busy() const { return pending_.valid(); }

  /// The outstanding plan has finished (it may still not be due).
  bool ready() const {
    return busy() && pending_.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
  }

  /// Starts `work` for the plan of slot k on a thread of its own.
  void ask(Slot k, std::function<Result()> work) {
    if (busy()) throw std::logic_error("PlannerThread::ask at slot " + std::to_string(k) + ": a plan is outstanding");
    asked_at_ = k;
    pending_ = std::async(std::launch::async, [work = std::move(work)] {
                 Timed timed;
                 runAtOrdinaryPriority([&] {
                   const auto start = std::chrono::steady_clock::now();
                   timed.result = work();
                   timed.work_ms = std::chrono::duration<double, std::milli>(
                                       std::chrono::steady_clock::now() - start).count();
                 });
                 return timed;
               }).share();
  }

  /// At slot k (called once per slot, slots in order): the outstanding plan
  /// if the rule says slot k adopts it, else nothing.
  std::optional<Taken> take(Slot k) {
    if (!busy()) return std::nullopt;
    const Slot due = asked_at_ + options_.latency_slots;
    if (k < due) return std::nullopt;
    if (!options_.wait_for_plans && !ready()) return std::nullopt;
    double wait_ms = 0.0;
    if (!ready()) {  // lock-step only: real time has returned above
      const auto start = std::chrono::steady_clock::now();
      pending_.wait();
      wait_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    }
    const Timed& timed = pending_.get();
    Taken taken{timed.result, asked_at_, due, k > due, timed.work_ms, wait_ms};
    pending_ = {};
    return taken;
  }

 private:
  struct Timed {
    Result result{};
    double work_ms = 0.0;
  };

  PlannerThreadOptions options_;
  std::shared_future<Timed> pending_;
  Slot asked_at_ = 0;
};

}  // namespace ugv
