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
// Cost: a rollout is one MPC solve per slot of the look-ahead, and a window's
// solve is a dense SLSQP over 2 ceil(window / block_slots) variables,
// together tenths of a second: this is for lock-step runs, where the slot
// waits for the controller (the controller process turns it off in real
// time, with a warning).
//
// Deterministic: no clock, no random draws. Owns its path; copyable.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "common/reference.hpp"
#include "common/types.hpp"
#include "controller/mpc/guidance/path_window.hpp"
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
  /// While the guide is on, the MPC's shooting intervals from the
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
  /// median 1.83 and 2.68 against 0.58 ms), past real time's budget; the guide is for lock-step only, and the
  /// controller process, which turns it off in real time, keeps the MPC's
  /// grid.
  std::vector<int> interval_slots;
  /// The window's solver.
  PathWindowOptions window;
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
  /// slots, the obstacles at their states at slot k, until `enough`.
  using RolloutFn = std::function<Rollout(Slot k, const Pose& start, const std::vector<Obstacle>& obstacles_now,
                                          int slots, const EnoughFn& enough)>;

  PathGuide(const PathGuideOptions& options, const ReferenceTrajectory& reference, double ts_s,
            double safety_radius, const InputLimits& limits);

  /// Brings the path up to slot k: drops one that has ended or no longer
  /// holds, and plans one when `wanted` (a route is in force) and it is time
  /// to look. `obstacles_now` are as the planner gets them (inflated).
  void update(Slot k, const Pose& robot, const std::vector<Obstacle>& obstacles_now, bool wanted,
              const RolloutFn& rollout);

  void shape(const ShapingContext& context, std::vector<Pose>& node_targets) override;
  /// With feed_forward, sets the reference input of each interval wholly
  /// inside the window to the path's mean input over it; otherwise, or
  /// outside the window, leaves them.
  void feedForward(const ShapingContext& context, std::vector<Input>& interval_inputs) const;

  /// The path's position at slot j, if j is inside the window in force.
  std::optional<Pose> at(Slot j) const;

  /// Windows planned and adopted so far.
  long planned() const { return planned_; }
  bool active() const { return path_.has_value(); }

 private:
  struct Path {
    Slot first = 0;            ///< states[0] is the state at slot first
    std::vector<Pose> states;  ///< slots first .. first + size - 1
    std::vector<Input> inputs;  ///< inputs[j] drives slot first + j to first + j + 1
    Slot planned_at = 0;
    std::vector<Obstacle> obstacles;  ///< as at planned_at
  };

  /// The obstacles differ from those the path was planned with.
  bool obstaclesMoved(Slot k, const std::vector<Obstacle>& obstacles_now) const;
  void plan(Slot k, const Pose& robot, const std::vector<Obstacle>& obstacles_now, const RolloutFn& rollout);

  PathGuideOptions options_;
  ReferenceTrajectory reference_;
  double ts_s_;
  double safety_radius_;
  InputLimits limits_;
  std::optional<Path> path_;
  Slot next_check_ = 0;
  long planned_ = 0;
};

}  // namespace ugv
