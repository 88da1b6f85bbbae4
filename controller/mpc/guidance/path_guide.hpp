// Path guidance for the MPC: the unicycle's own way past the next obstacle.
//
// The route planner (route_planner.hpp) picks the side and the timing on a
// 0.1 m, 0.3 s grid for a point robot, and a 1 s MPC follows it: it leaves
// its reference later and comes back to it later than a unicycle with the
// same limits could, and overshoots after each merge (design.md, "Where the
// excess over the bound sits"). The path guide looks further: it rolls the
// guided MPC itself forward, noise-free, from the estimate with the
// obstacles predicted at constant velocity (the rollout the planner hands
// it), cuts out the first window where that rollout leaves its reference,
// widened by lead_s before and trail_s after, and optimises the unicycle's
// path over that window with the rollout's inputs as the start and its
// state at the window's end as the end (path_window.hpp). While the window
// lasts, the MPC's node targets inside it are the optimised path's
// positions and (feed_forward) headings, and the intervals inside it take
// the path's inputs as their reference inputs; elsewhere the targets are
// what the other shapers left.
//
// A rollout that the look-ahead cuts off before it is back on its
// reference is not planned from: its window would have to end where the
// unguided MPC is mid-detour. Unless that window starts now, the guide looks
// again at the window's start, with the whole look-ahead in front of it.
//
// When: only while the route planner has a route in force (the caller says
// so), at most every check_every_slots while no window is ahead; again as
// soon as a window ends; and at once when the robot's estimate strays
// replan_deviation_m from the path, or the obstacles are no longer where the
// plan predicted them (one appeared or went, moved off its predicted track,
// or its disc changed by more than obstacle_change_m). A window's solve
// that is not feasible (a disc or the end state breached) is dropped, and the
// targets stay the other shapers'.
//
// Where: on a planner thread beside the slot loop (planner_thread.hpp). The
// rollout and the window solve of a look at slot k work on a snapshot of
// slot k (the planner's copy, the estimate, the obstacles) and the window is
// adopted at slot k + latency_slots by the thread's rule: in lock-step at
// exactly that slot, in real time there or, late, at the first slot after
// it is ready. The window then starts no sooner than its adoption slot. A
// window whose obstacles have moved by then (as above), that has ended, or
// from which the estimate has strayed, is dropped at once and the guide
// looks again. Cost: a rollout is one MPC solve per slot of the look-ahead
// and a window's solve a dense SLSQP over 2 ceil(window / block_slots)
// variables, together tenths of a second, off the slot's critical path.
//
// Counts (GuideCounts) and per-slot events (GuideEvent) say what it did.
//
// Deterministic: no clock, no random draws; the adoption slot follows the
// rule alone except for a late plan in real time, which is counted. Owns its
// path and its outstanding plan; copyable (a copy shares the outstanding
// plan, whose result is immutable, and adopts it by the same rule).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "common/reference.hpp"
#include "common/types.hpp"
#include "controller/mpc/guidance/path_window.hpp"
#include "controller/mpc/guidance/planner_thread.hpp"
#include "controller/mpc/guidance/target_shaper.hpp"

namespace ugv {

struct PathGuideOptions {
  /// Turn path guidance on. Off leaves the targets to the route planner and
  /// the detour guide.
  bool enabled = true;
  /// How far the rollout looks ahead, seconds.
  double look_ahead_s = 6.0;
  /// The rollout counts as off its reference beyond this distance (m): a
  /// detour's size, well above what a rollout from a noisy estimate starts
  /// with.
  double off_reference_m = 0.03;
  /// The window starts this long before the rollout leaves its reference and
  /// ends this long after it is back (s): room to leave later and rejoin
  /// sooner than the rollout does. 1.0 and 1.5 s score alike (seeds 21-28:
  /// 8.76 (8.99) / 14.97 (15.10) cm) with larger windows to solve.
  double lead_s = 0.5;
  double trail_s = 1.0;
  /// Slots between checks for a window while none is ahead.
  int check_every_slots = 50;
  /// The path is planned again when the estimate strays this far from it
  /// (m). Seeds 21-28, median (worst) mean error, circle / eight: 0.1 gives
  /// 8.76 (8.92) / 15.01 (15.08) cm, 0.15 8.76 (8.92) / 15.10 (15.21); 0.05
  /// plans again every few slots while a disc holds the robot back (circle
  /// seed 21: 8.83 cm against 8.74, in 1.7 times the run time).
  double replan_deviation_m = 0.1;
  /// ... or an obstacle's predicted centre or disc radius moves this much (m).
  double obstacle_change_m = 0.02;
  /// Inside the window, hand the MPC the path's headings and inputs too, not
  /// only its positions: the path is a unicycle's, so from a state on it the
  /// MPC's cheapest plan is the path itself. With positions alone the MPC
  /// weighed them against the reference's headings and feed-forward, and
  /// drove each window 3-13 % above the path's planned cost (eight seed 21).
  /// Seeds 21-28, median (worst) mean error, circle / eight: 8.57 (8.77) /
  /// 14.62 (14.71) cm, against 8.71 (8.89) / 14.95 (15.05) with positions
  /// only. Leaving the path's own input steps out of the MPC's rate term as
  /// well was no better there: 8.60 (8.86) / 14.58 (14.77).
  bool feed_forward = true;
  /// While the guide is on (and, by default, a window is in force: see
  /// interval_slots_in_windows_only), the MPC's shooting intervals from the
  /// horizon's start, the last one repeated to the horizon's end
  /// (shootingGridFrom); empty keeps controller.mpc.interval_slots. The
  /// circle and the eight set [5, 5, 5, 5, 10]: over the paper's 100 slots
  /// [5 x 4, 10 x 8]. The point run, which plans no route, keeps its grid.
  /// The path turns at the input limits within 0.1 s blocks, which 0.2 s
  /// intervals cannot follow, and how closely the MPC keeps to it over the
  /// first 0.2 s decides where the robot goes. Seeds 29-44, median (worst)
  /// mean error, circle / eight: the MPC's [5, 5, 10, 20 x 4] 8.58 (8.76) /
  /// 14.59 (14.85) cm; [5, 5, 10 x 9] 8.49 (8.73) / 14.53 (14.71);
  /// [5 x 4, 10 x 8] 8.45 (8.69) / 14.45 (14.63). With exact readings
  /// (eight seed 21): 13.62, 13.52 and, with 5 slots throughout, 13.49 cm
  /// in 5.5 times the run time. [5, 5, 10 x 9] and [5 x 4, 10 x 8] cost 3.2
  /// and 4.6 times the solve per slot of the MPC's grid (eight, guide off,
  /// median 1.83 and 2.68 against 0.58 ms).
  std::vector<int> interval_slots;
  /// Solve over interval_slots only in the slots with a window in force
  /// (from its adoption to its end), and over controller.mpc.interval_slots
  /// elsewhere, where there is no path for the finer grid to follow: the
  /// finer grid costs 2.8 times the solve (circle seed 9101). Seeds 21-28,
  /// median (worst) mean error, circle / eight: 8.46 (8.61) / 14.48
  /// (14.77) cm against 8.45 (8.59) / 14.44 (14.79) with it in every slot;
  /// seeds 29-36: 8.53 (8.71) / 14.40 (14.57) against 8.59 (8.72) / 14.43
  /// (14.59). false: interval_slots in every slot while the guide is on.
  bool interval_slots_in_windows_only = true;
  /// The rollout's MPC plans every this many slots and applies its plan's
  /// inputs open loop in between (the rollout is noise-free, so between
  /// plans the robot goes where the plan predicts). 1 plans every slot.
  /// Seeds 21-22, latency 100, circle / eight: every slot 8.57, 8.49 /
  /// 14.38, 14.58 cm, slowest look of a run 13-25 s (loaded 2-core host);
  /// 5: 8.58, 8.53 / 14.34, 14.47 cm, 4.5-12 s; 5 on the MPC's own grid
  /// (rollout_fine_grid false): 8.52, 8.55 / 14.35, 14.64 cm, 1.6-8 s.
  int rollout_stride_slots = 5;
  /// The rollout's MPC solves over interval_slots (the guided grid), as the
  /// MPC it predicts; false (the default): over controller.mpc.interval_slots,
  /// a solve 4.6 times cheaper. The rollout only finds where the unguided
  /// robot leaves its reference and seeds the window's solve, and the
  /// coarse grid's rollout seeded it as well: seeds 21-28 (5-slot
  /// constraint stride, relative_tolerance 1e-6), circle / eight, 8.45
  /// (8.59) / 14.44 (14.79) cm against 8.57 (8.99) / 14.47 (14.77) on the
  /// guided grid, lock-step waits 0.65 / 0.37 s a run against 0.71 / 0.52;
  /// seeds 29-36, 8.59 (8.72) / 14.43 (14.59) against 8.60 (8.74) / 14.44
  /// (14.67) (relative_tolerance 1e-8 there).
  bool rollout_fine_grid = false;
  /// The window's solver.
  PathWindowOptions window;
  /// Slots from the look that asks for a window to the slot that adopts it
  /// (PlannerThreadOptions::latency_slots); wait_for_plans is set by the
  /// run's mode (the controller process clears it in real time). 100 slots
  /// (1 s) is about the slowest look on a quiet 2-core host, so real time
  /// adopts most windows at the slot lock-step does, and lock-step's figures
  /// are what real time can do. Seeds 21-22, circle / eight, planning every
  /// slot on the guided grid: 0 (adopted at the slot that looked, which
  /// waits for the whole look) 8.57, 8.57 / 14.41, 14.44 cm; 100: 8.57,
  /// 8.49 / 14.38, 14.58; 200: 8.76, 8.71 / 14.79, 14.82 (a window starts
  /// no sooner than its adoption, and the next look waits for it).
  PlannerThreadOptions planner{100, true};
};

/// What the path guide did in one slot: a bit set of these.
enum GuideEvent : int {
  kGuideAsked = 1,        ///< a look was handed to the planner thread
  kGuideAdopted = 2,      ///< a window was adopted
  kGuideLate = 4,         ///< a look was taken after its due slot (real time only)
  kGuideDropped = 8,      ///< a window came back no longer valid: dropped
  kGuideInfeasible = 16,  ///< a window's solve came back infeasible or no better
};

/// What the path guide did over a run so far.
struct GuideCounts {
  long asked = 0;         ///< looks handed to the planner thread
  long adopted = 0;       ///< windows adopted (late ones included)
  long adopted_late = 0;  ///< windows adopted after their due slot
  long late = 0;          ///< looks taken after their due slot, whatever they held
  long dropped = 0;
  long infeasible = 0;
};

/// The guided MPC's noise-free rollout from slot k: the state after each
/// slot (states[j] after slot k + j) and the input it applied.
struct Rollout {
  std::vector<Pose> states;
  std::vector<Input> inputs;
};

class PathGuide final : public TargetShaper {
 public:
  /// Says after the rollout's slot k + j, at state `s`, whether it has seen enough.
  using EnoughFn = std::function<bool(int j, const Pose& s)>;
  /// Rolls the guided MPC out from `start` at slot k for at most `slots`
  /// slots, the obstacles at their states at slot k, until `enough`. Runs on
  /// the planner thread: it must own what it reads.
  using RolloutFn = std::function<Rollout(Slot k, const Pose& start, const std::vector<Obstacle>& obstacles_now,
                                          int slots, const EnoughFn& enough)>;
  /// Makes a RolloutFn from the caller's state now (called only when the
  /// guide looks, on the slot loop's thread).
  using RolloutSnapshotFn = std::function<RolloutFn()>;

  PathGuide(const PathGuideOptions& options, const ReferenceTrajectory& reference, double ts_s,
            double safety_radius, const InputLimits& limits);

  /// Brings the path up to slot k: adopts a window the planner thread's
  /// rule says is due, drops one that has ended or no longer holds, and asks
  /// for one when `wanted` (a route is in force), none is outstanding and it
  /// is time to look. `obstacles_now` are as the planner gets them (inflated).
  void update(Slot k, const Pose& robot, const std::vector<Obstacle>& obstacles_now, bool wanted,
              const RolloutSnapshotFn& snapshot);

  void shape(const ShapingContext& context, std::vector<Pose>& node_targets) override;
  /// With feed_forward, sets the reference input of each interval wholly
  /// inside the window to the path's mean input over it; otherwise, or
  /// outside the window, leaves them.
  void feedForward(const ShapingContext& context, std::vector<Input>& interval_inputs) const;

  /// The path's position at slot j, if j is inside the window in force.
  std::optional<Pose> at(Slot j) const;

  const GuideCounts& counts() const { return counts_; }
  /// GuideEvent bits of the last update's slot.
  int slotEvents() const { return slot_events_; }
  /// The planner thread's wall time (ms) on the plan taken at the last
  /// update's slot; 0 when none was.
  double slotWorkMs() const { return slot_work_ms_; }
  /// How long the last update's slot waited for that plan (lock-step), ms.
  double slotWaitMs() const { return slot_wait_ms_; }
  bool active() const { return path_.has_value(); }
  /// A look is outstanding and its planner thread has finished it.
  bool lookReady() const { return thread_.ready(); }

 private:
  struct Path {
    Slot first = 0;            ///< states[0] is the state at slot first
    std::vector<Pose> states;  ///< slots first .. first + size - 1
    std::vector<Input> inputs;  ///< inputs[j] drives slot first + j to first + j + 1
    Slot planned_at = 0;
    std::vector<Obstacle> obstacles;  ///< as at planned_at
  };
  /// What a look hands back from the planner thread.
  struct Look {
    enum class Outcome { kNothing, kLookAgain, kInfeasible, kWindow };
    Outcome outcome = Outcome::kNothing;
    std::optional<Path> path;  ///< kWindow
    int look_again_in = 0;     ///< kLookAgain: slots from the look
  };
  /// What a look needs that does not change over a run, shared with the thread.
  struct Context {
    PathGuideOptions options;
    ReferenceTrajectory reference;
    double ts_s;
    double safety_radius;
    InputLimits limits;
  };

  /// The look of slot k (on the planner thread).
  static Look look(const Context& context, Slot k, const Pose& robot, const std::vector<Obstacle>& obstacles_now,
                   const RolloutFn& rollout);
  /// Why `path` no longer holds at slot k for the robot at `robot`, or nullptr if it does.
  const char* invalid(const Path& path, Slot k, const Pose& robot, const std::vector<Obstacle>& obstacles_now) const;
  /// The obstacles differ from those `path` was planned with.
  bool obstaclesMoved(const Path& path, Slot k, const std::vector<Obstacle>& obstacles_now) const;
  /// Adopts or drops the plan taken at slot k.
  void settle(Slot k, const Pose& robot, const std::vector<Obstacle>& obstacles_now,
              PlannerThread<Look>::Taken taken);
  /// Takes the outstanding plan if it is due at slot k, and settles it.
  void takeDue(Slot k, const Pose& robot, const std::vector<Obstacle>& obstacles_now);

  const PathGuideOptions& options() const { return context_->options; }

  std::shared_ptr<const Context> context_;
  std::optional<Path> path_;
  PlannerThread<Look> thread_;
  Slot next_check_ = 0;
  GuideCounts counts_;
  int slot_events_ = 0;
  double slot_work_ms_ = 0.0;
  double slot_wait_ms_ = 0.0;
};

}  // namespace ugv
