// Why each extra of the MPC beyond the NLP exists: every test runs a nominal
// scenario with the extra and without it, and checks what fails without it
// (docs/results.md, "What each extra of the MPC buys", has the figures over
// seeds 1-5). The unit-level ablations are beside their stages: the fallback
// pool in tests/controller/mpc/plan_selection_test.cpp, the warm start's
// primitives and the inside-margin retreat in mpc_planner_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>

#include "tests/acceptance/run_scenario.hpp"

namespace ugv {
namespace {

// Point stabilisation at N = 20 (0.2 s, intervals of 5, 5 and 10 slots),
// with one more setting when `ablation` is not empty.
RunMetrics shortHorizonPoint(std::uint64_t seed, const std::string& ablation = "") {
  std::vector<std::string> overrides{"controller.mpc.horizon_slots=20", "controller.mpc.interval_slots=[5,5,10]"};
  if (!ablation.empty()) overrides.push_back(ablation);
  return runScenario("point_stabilization", seed, overrides);
}

// N = 20 (0.2 s) sees nothing of the way round the obstacle on the line to
// the goal: the nearest reachable point to the goal is on the obstacle's
// near side, and there the robot stays. The detour guide's waypoints lead it
// round.
TEST(MpcAblation, WithoutTheDetourGuideAShortHorizonNeverLeavesTheStart) {
  const RunMetrics with_guide = shortHorizonPoint(1);
  const RunMetrics without_guide = shortHorizonPoint(1, "controller.mpc.detour.enabled=false");
  EXPECT_EQ(with_guide.collisions, 0);
  EXPECT_LT(with_guide.steady_state_position_error_m, 0.05);
  // The start is 2.12 m from the goal.
  EXPECT_GT(without_guide.steady_state_position_error_m, 1.5);
}

// At a resting goal a full heading weight makes a short-horizon robot turn
// to the goal's heading while still away from it, and a unicycle cannot
// move sideways: it parks beside the goal, or never commits to a way round
// the obstacle. The relief lets it close the distance first. Seeds 1-5 at
// N = 20: 0.1-0.7 cm off with it; without, seeds 1-4 never leave
// the start (2.1 m) and seed 5 parks 0.18 cm off (docs/results.md).
TEST(MpcAblation, WithoutTheHeadingReliefAShortHorizonStaysAwayFromTheGoal) {
  const RunMetrics relieved = shortHorizonPoint(3);
  const RunMetrics fixed = shortHorizonPoint(3, "controller.mpc.heading_relief_distance_m=0");
  EXPECT_EQ(relieved.collisions, 0);
  EXPECT_LT(relieved.steady_state_position_error_m, 0.03);
  EXPECT_GT(fixed.steady_state_position_error_m, 0.5);
}

// The eight's moving obstacle 4 closes the short way over static obstacle 1
// just when the reference runs there; a 1 s MPC takes it and falls behind.
TEST(MpcAblation, WithoutTheRoutePlannerTheEightFallsFarBehind) {
  const RunMetrics with_route = runScenario("eight", 1);
  const RunMetrics without_route = runScenario("eight", 1, {"controller.mpc.route.enabled=false"});
  EXPECT_EQ(with_route.collisions, 0);
  EXPECT_LE(with_route.mean_position_error_m, 0.20);
  EXPECT_GT(without_route.mean_position_error_m, 2.0 * with_route.mean_position_error_m);
}

// The warm start's motion primitives break the symmetry of a goal straight
// behind an obstacle: without them SQP starts from the shifted plan and the
// feed-forward (zero at a resting goal) only, and on some seeds the robot is
// slow to commit to a way round, or never does. Seeds 1-3, mean error: with
// them 19.9, 20.8 and 20.3 cm; without, 99.9 cm (seed 1 stands at the start
// for most of the run), 24.9 and 20.8 cm.
TEST(MpcAblation, WithoutTheWarmStartPrimitivesThePointRunCanStallAtTheObstacle) {
  double worst_with = 0.0, worst_without = 0.0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const RunMetrics with_primitives = runScenario("point_stabilization", seed);
    const RunMetrics without =
        runScenario("point_stabilization", seed, {"controller.mpc.warm_start.motion_primitives=false"});
    EXPECT_EQ(with_primitives.collisions, 0) << "seed " << seed;
    worst_with = std::max(worst_with, with_primitives.mean_position_error_m);
    worst_without = std::max(worst_without, without.mean_position_error_m);
  }
  EXPECT_GT(worst_without, 1.5 * worst_with);
}

// With move blocking the one-slot shift keeps a plan that turns in place
// for its first interval and drives after it waiting a whole interval each
// slot; against the obstacle's disc the point robot then stands for 0.2-0.5
// s. Seed 190 (not an evaluation seed): within 5 cm of the goal by 2.88 s
// with the advanced shift, 3.71 s without (two stands, 0.74-0.92 s and
// 1.37-1.84 s; docs/results.md).
TEST(MpcAblation, WithoutTheAdvancedShiftThePointRobotWaitsAtTheObstacle) {
  const RunMetrics advanced = runScenario("point_stabilization", 190);
  const RunMetrics shifted = runScenario("point_stabilization", 190, {"controller.mpc.warm_start.advanced_plan=false"});
  EXPECT_EQ(advanced.collisions, 0);
  EXPECT_LT(advanced.settling_time_s, 3.1);
  EXPECT_GT(shifted.settling_time_s, 3.5);
}

// The route's grid (0.1 m) keeps the robot about a cell beyond an obstacle's
// disc, where the least-error path hugs it; pulling each node target from
// the route's point towards the reference, up to 2 cm from the disc,
// narrows the pass. The path guide takes over the targets wherever it has a
// window, so the pull is measured on the route alone, without it. Eight,
// seeds 1-3: 15.73, 14.88, 15.24 cm with the pull, 16.53, 16.07, 15.82 cm
// without (docs/results.md); with the path guide on, 15.11, 14.83, 15.00 cm
// with the pull and 15.61, 14.95 (seeds 1-2) without.
TEST(MpcAblation, WithoutTheRoutePullTheEightPassesObstaclesWider) {
  const std::string route_alone = "controller.mpc.path.enabled=false";
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    const RunMetrics pulled = runScenario("eight", seed, {route_alone});
    const RunMetrics unpulled =
        runScenario("eight", seed, {route_alone, "controller.mpc.route.pull_clearance_m=-1"});
    EXPECT_EQ(pulled.collisions, 0) << "seed " << seed;
    EXPECT_GT(unpulled.mean_position_error_m, pulled.mean_position_error_m + 0.004) << "seed " << seed;
  }
}

// The route is drawn for a point on a 0.1 m, 0.3 s grid and the MPC sees
// 1 s of it: it leaves its reference too early and rejoins it late. The
// path guide hands it the unicycle's optimised way past each obstacle
// instead. Circle, seeds 1-5: 8.75, 8.97, 8.79, 8.76, 8.62 cm with it,
// 9.34, 9.57, 9.24, 9.37, 9.03 cm without (docs/results.md).
TEST(MpcAblation, WithoutThePathGuideTheCircleLeavesAndRejoinsItsReferenceLate) {
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    const RunMetrics guided = runScenario("circle", seed);
    const RunMetrics unguided = runScenario("circle", seed, {"controller.mpc.path.enabled=false"});
    EXPECT_EQ(guided.collisions, 0) << "seed " << seed;
    EXPECT_GE(guided.min_clearance_m, 0.15) << "seed " << seed;
    EXPECT_GT(unguided.mean_position_error_m, guided.mean_position_error_m + 0.002) << "seed " << seed;
  }
}

// SLSQP's cost-change test stops some solves a few millimetres short of the
// constraints; without the second pass each of them is a fallback. Most of
// those gaps are multiple shooting's dynamics defects, which the condensed
// solve has none of (circle seed 1, 20 s: 12 fallbacks without the pass
// multiple-shooting, 2 condensed, none with it either way).
TEST(MpcAblation, WithoutThePolishPassConvergedSolvesFallBack) {
  for (const std::string formulation : {"multiple_shooting", "condensed"}) {
    const std::vector<std::string> polished_run{"duration_s=20", "controller.mpc.formulation=" + formulation};
    std::vector<std::string> unpolished_run = polished_run;
    unpolished_run.push_back("controller.mpc.polish=false");
    const RunMetrics polished = runScenario("circle", 1, polished_run);
    const RunMetrics unpolished = runScenario("circle", 1, unpolished_run);
    EXPECT_LE(polished.solver_fallbacks, 2) << formulation;
    EXPECT_LE(polished.solver_fallbacks, unpolished.solver_fallbacks) << formulation;
    if (formulation == "multiple_shooting") {
      EXPECT_GE(unpolished.solver_fallbacks, 10);
    }
  }
}

}  // namespace
}  // namespace ugv
