// The MPC planner on situations whose answer is known: bounds, the
// point-stabilisation deadlock, obstacle clearance along the whole predicted
// path, the fallback when SQP cannot deliver a feasible plan, and a plan
// whose deadline has passed before the solve.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/angles.hpp"
#include "common/unicycle.hpp"
#include "controller/mpc/mpc_decision.hpp"
#include "controller/mpc/mpc_planner.hpp"

namespace ugv {
namespace {

ReferenceTrajectory pointGoal() { return ReferenceTrajectory({ReferenceKind::kPoint, 5.0, 50.0, {1.5, 1.5, 0.0}}); }

const Obstacle kObstacleOnTheLine{0, 0.5, 0.5, 0.0, 0.0, 0.15};

TEST(MpcPlanner, PlanCoversTheHorizonWithinTheInputBounds) {
  MpcOptions options;
  const ReferenceTrajectory circle({ReferenceKind::kCircle, 5.0, 50.0, {}});
  MpcPlanner planner(options, circle);
  const MpcPlan plan = planner.plan(0, Pose{5.0, 0.0, kPi / 2}, {});
  EXPECT_EQ(plan.status, MpcStatus::kOptimal);
  ASSERT_EQ(plan.slot_inputs.size(), 100u);
  EXPECT_EQ(plan.node_states.size(), defaultShootingGrid(100).size() + 1);
  for (const Input& u : plan.slot_inputs) {
    EXPECT_LE(std::abs(u.v), options.limits.max_speed + 1e-9);
    EXPECT_LE(std::abs(u.omega), options.limits.max_yaw_rate + 1e-9);
  }
}

TEST(MpcPlanner, TracksTheCircleAtItsFeedForwardWithAPerfectModel) {
  MpcOptions options;
  const ReferenceTrajectory circle({ReferenceKind::kCircle, 5.0, 50.0, {}});
  MpcPlanner planner(options, circle);
  Pose s{5.0, 0.0, kPi / 2};
  Input applied;
  for (Slot k = 0; k < 300; ++k) {
    applied = planner.plan(k, s, {}).slot_inputs[0];
    s = stepUnicycle(s, applied, options.problem.ts_s);
  }
  // Starting from rest the rate penalty ramps the speed up; after 3 s the
  // robot is on the reference, driving at v = R w = 0.628 m/s, w = 0.126 rad/s.
  const Pose r = circle.poseAt(3.0);
  EXPECT_LT(std::hypot(s.x - r.x, s.y - r.y), 0.01);
  EXPECT_NEAR(applied.v, 5.0 * 2 * kPi / 50, 0.01);
  EXPECT_NEAR(applied.omega, 2 * kPi / 50, 0.01);
}

TEST(MpcPlanner, DefaultGridEndsExactlyAtTheHorizon) {
  EXPECT_EQ(defaultShootingGrid(100), (std::vector<int>{5, 5, 10, 20, 20, 20, 20}));
  EXPECT_EQ(defaultShootingGrid(10), (std::vector<int>{5, 5}));
  EXPECT_EQ(defaultShootingGrid(15), (std::vector<int>{5, 5, 5}));
  EXPECT_EQ(defaultShootingGrid(50), (std::vector<int>{5, 5, 10, 20, 10}));
}

TEST(MpcPlanner, AGridPatternRepeatsItsLastIntervalAndEndsAtTheHorizon) {
  EXPECT_EQ(shootingGridFrom({5, 5, 5, 5, 10}, 100), (std::vector<int>{5, 5, 5, 5, 10, 10, 10, 10, 10, 10, 10, 10}));
  EXPECT_EQ(shootingGridFrom({5, 10}, 30), (std::vector<int>{5, 10, 10, 5}));
  EXPECT_EQ(shootingGridFrom({5, 5, 5, 5, 10}, 15), (std::vector<int>{5, 5, 5}));
  EXPECT_EQ(shootingGridFrom({7}, 20), (std::vector<int>{7, 7, 6}));
  EXPECT_TRUE(shootingGridFrom({}, 100).empty());
  EXPECT_THROW(shootingGridFrom({5, 0}, 100), std::invalid_argument);  // would never reach the horizon
}

TEST(MpcPlanner, TheGuidesFinerGridHoldsInEverySlotWhileTheGuideIsOnWhenAskedTo) {
  const ReferenceTrajectory circle({ReferenceKind::kCircle, 5.0, 50.0, {}});
  MpcOptions options;
  options.guidance.path.interval_slots = {5, 5, 5, 5, 10};
  options.guidance.path.interval_slots_in_windows_only = false;
  MpcPlanner guided(options, circle);
  EXPECT_EQ(guided.plan(0, Pose{5.0, 0.0, kPi / 2}, {}).node_states.size(), 13u);  // 5 x 4, 10 x 8
  options.guidance.path.enabled = false;
  MpcPlanner unguided(options, circle);
  EXPECT_EQ(unguided.plan(0, Pose{5.0, 0.0, kPi / 2}, {}).node_states.size(), 8u);  // the default 7
}

// Closed loop with a perfect model round the circle, with a disc on the
// reference 2.4 s ahead: the route planner takes a way round it, the path
// guide plans a window, and the MPC solves over the guide's grid exactly
// from the slot that adopts the window until the window ends.
TEST(MpcPlanner, TheGuidesFinerGridHoldsOnlyWhileAWindowIsInForce) {
  const ReferenceTrajectory circle({ReferenceKind::kCircle, 5.0, 50.0, {}});
  MpcOptions options;
  options.guidance.path.interval_slots = {5, 5, 5, 5, 10};
  ASSERT_TRUE(options.guidance.path.interval_slots_in_windows_only);  // the default
  MpcPlanner planner(options, circle);
  const std::vector<Obstacle> disc{Obstacle{0, 5.0 * std::cos(0.3), 5.0 * std::sin(0.3), 0.0, 0.0, 0.15}};
  Pose s{5.0, 0.0, kPi / 2};
  Slot adopted = -1, back_on_own_grid = -1;
  for (Slot k = 0; k < 600 && back_on_own_grid < 0; ++k) {
    const MpcPlan plan = planner.plan(k, s, disc);
    if (plan.guide_events & kGuideAdopted) adopted = k;
    const size_t nodes = plan.node_states.size();
    if (adopted < 0) {
      ASSERT_EQ(nodes, 8u) << "slot " << k << ": no window yet, so the MPC's own 7 intervals";
    } else if (nodes == 8u) {
      back_on_own_grid = k;
      EXPECT_GT(k, adopted + 100) << "a window lasts longer than the horizon";
    } else {
      ASSERT_EQ(nodes, 13u) << "slot " << k << ": the window adopted at slot " << adopted << " is in force";
      ASSERT_FALSE(plan.path_window.empty() && k < adopted + 100) << "slot " << k;
    }
    s = stepUnicycle(s, plan.slot_inputs[0], options.problem.ts_s);
  }
  ASSERT_GE(adopted, 0) << "no window was adopted";
  EXPECT_GT(back_on_own_grid, adopted) << "the window never ended";
  EXPECT_EQ(planner.guideCounts().adopted, 1);
}

// Closed loop with a perfect model from the paper's point-stabilisation start:
// the obstacle sits on the start-goal line and the start is 1.7 cm outside the
// inflated disc. The robot must leave the start and reach the goal without
// ever entering the safety radius.
TEST(MpcPlanner, PointStabilisationDoesNotDeadlockAndKeepsClear) {
  MpcOptions options;
  options.problem.weights.state = {100, 100, 0.05};
  options.problem.weights.terminal = {500, 500, 5};
  options.problem.weights.input = {0.05, 0.005};
  options.problem.weights.input_rate = {0.05, 0.005};
  options.solver.formulation = SlsqpFormulation::kMultipleShooting;  // as point_stabilization.yaml
  MpcPlanner planner(options, pointGoal());
  Pose s{0.0, 0.0, 0.0};
  double closest = 1e9;
  for (Slot k = 0; k < 1000; ++k) {
    const MpcPlan plan = planner.plan(k, s, {kObstacleOnTheLine});
    s = stepUnicycle(s, plan.slot_inputs[0], options.problem.ts_s);
    closest = std::min(closest, std::hypot(s.x - 0.5, s.y - 0.5));
  }
  EXPECT_GE(closest, 0.54 + 0.15 - 2e-3);  // the safety radius, to solver tolerance
  EXPECT_LT(std::hypot(s.x - 1.5, s.y - 1.5), 0.01);
  EXPECT_LT(std::abs(wrapAngle(s.theta)), degToRad(2.0));
  EXPECT_EQ(planner.fallbacks(), 0);
}

// Noise has put the estimate 0.9 cm inside the inflated disc, side-on to the
// obstacle (heading -38 deg, the way out at -128 deg), as in a short-horizon
// point run (N = 20, seed 1). The retreat used to be asked at 0.25 V_max
// from the first node on: 12.5 mm by t = 0.05 s, where a side-on unicycle,
// which must turn first, reaches at most V W t^2 / 2 = 3 mm. Every solve
// failed and the robot stayed stopped there. The retreat asked of it now
// grows with what it can reach from its heading.
TEST(MpcPlanner, RetreatsFromInsideTheMarginWhenSideOnWithAShortHorizon) {
  MpcOptions options;
  options.problem.horizon_slots = 20;
  options.problem.interval_slots = {5, 5, 10};
  MpcPlanner planner(options, pointGoal());
  Pose s{0.078, -0.035, degToRad(-38.0)};
  const double inflated = 0.54 + 0.15;
  const double start_distance = std::hypot(s.x - 0.5, s.y - 0.5);
  ASSERT_LT(start_distance, inflated - 0.008);
  double closest = start_distance;
  for (Slot k = 0; k < 200; ++k) {
    const MpcPlan plan = planner.plan(k, s, {kObstacleOnTheLine});
    ASSERT_NE(plan.status, MpcStatus::kFallbackShifted) << "slot " << k;
    ASSERT_NE(plan.status, MpcStatus::kFallbackStop) << "slot " << k;
    s = stepUnicycle(s, plan.slot_inputs[0], options.problem.ts_s);
    closest = std::min(closest, std::hypot(s.x - 0.5, s.y - 0.5));
  }
  EXPECT_GE(closest, start_distance - 2e-3);  // never closer, to solver tolerance
  EXPECT_GE(std::hypot(s.x - 0.5, s.y - 0.5), inflated - 2e-3);  // out of the margin within 2 s
  EXPECT_EQ(planner.fallbacks(), 0);
}

TEST(MpcPlanner, PredictedPathKeepsTheSafetyRadiusFromAMovingObstacle) {
  // An obstacle crossing the circle ahead of the robot, as moving obstacle 2
  // of Experiment 1 does.
  MpcOptions options;
  const ReferenceTrajectory circle({ReferenceKind::kCircle, 5.0, 50.0, {}});
  MpcPlanner planner(options, circle);
  const Obstacle crossing{1, 5.5, 0.6, kPi, 0.5, 0.15};  // at x = 5 when the robot reaches y = 0.6
  const MpcPlan plan = planner.plan(0, Pose{5.0, 0.0, kPi / 2}, {crossing});
  ASSERT_EQ(plan.status, MpcStatus::kOptimal);
  EXPECT_GT(plan.obstacle_constraints, 0);
  Pose s{5.0, 0.0, kPi / 2};
  for (size_t j = 0; j < plan.slot_inputs.size(); ++j) {
    s = stepUnicycle(s, plan.slot_inputs[j], options.problem.ts_s);
    const double t = (j + 1) * options.problem.ts_s;
    const double d = std::hypot(s.x - (5.5 - 0.5 * t), s.y - 0.6);
    // Every slot, not just the nodes, keeps the body (0.34 m) clear.
    EXPECT_GT(d, 0.34 + 0.15) << "slot " << j;
  }
}

// How deep, summed over the slots of `inputs` from `start`, the robot gets
// into the obstacles' inflated discs (safety radius 0.54 m + radius).
double intrusion(const Pose& start, const std::vector<Input>& inputs, const std::vector<Obstacle>& obstacles) {
  Pose s = start;
  double sum = 0.0;
  for (const Input& u : inputs) {
    s = stepUnicycle(s, u, 0.01);
    for (const Obstacle& o : obstacles) sum += std::max(0.0, 0.54 + o.radius - std::hypot(s.x - o.x, s.y - o.y));
  }
  return sum;
}

TEST(MpcPlanner, FallsBackToAWarmStartWhenTheOldPlanDrivesIntoAnObstacle) {
  MpcPlanner planner(MpcOptions{}, pointGoal());
  const Pose start{0.0, 0.0, kPi / 4};  // facing the goal
  const MpcPlan first = planner.plan(0, start, {});
  ASSERT_EQ(first.status, MpcStatus::kOptimal);
  ASSERT_GT(first.slot_inputs[1].v, 0.5);  // on its way to the goal
  // Obstacles now reported 0.35 m ahead on that line and 0.42 m behind: the
  // robot is inside both inflated discs (0.69 m), no plan can retreat from
  // both at once as the MPC requires, and SQP fails. The old plan drives on
  // into the one ahead; the fallback is the warm start that intrudes least.
  const std::vector<Obstacle> obstacles{{0, 0.25, 0.25, 0.0, 0.0, 0.15}, {1, -0.3, -0.3, 0.0, 0.0, 0.15}};
  const MpcPlan second = planner.plan(1, start, obstacles);
  ASSERT_EQ(second.status, MpcStatus::kFallbackWarmStart);
  EXPECT_EQ(planner.fallbacks(), 1);
  const std::vector<Input> shifted(first.slot_inputs.begin() + 1, first.slot_inputs.end());
  EXPECT_LT(intrusion(start, second.slot_inputs, obstacles), intrusion(start, shifted, obstacles));
}

TEST(MpcPlanner, FallsBackToTheShiftedPreviousPlanAndThenStops) {
  MpcPlanner planner(MpcOptions{}, pointGoal());
  const MpcPlan first = planner.plan(0, Pose{0.0, 0.0, 0.0}, {});
  ASSERT_EQ(first.status, MpcStatus::kOptimal);
  // A non-finite estimate (a corrupted state) can never yield a plan.
  const Pose corrupted{std::nan(""), 0.0, 0.0};
  const MpcPlan second = planner.plan(1, corrupted, {});
  EXPECT_EQ(second.status, MpcStatus::kFallbackShifted);
  ASSERT_EQ(second.slot_inputs.size(), first.slot_inputs.size());
  for (size_t j = 0; j + 1 < first.slot_inputs.size(); ++j) {
    EXPECT_EQ(second.slot_inputs[j].v, first.slot_inputs[j + 1].v);
    EXPECT_EQ(second.slot_inputs[j].omega, first.slot_inputs[j + 1].omega);
  }
  EXPECT_EQ(second.slot_inputs.back().v, 0.0);  // the shifted plan ends stopped
  EXPECT_EQ(planner.fallbacks(), 1);

  MpcPlanner fresh(MpcOptions{}, pointGoal());
  const MpcPlan none = fresh.plan(0, corrupted, {});
  EXPECT_EQ(none.status, MpcStatus::kFallbackStop);
  for (const Input& u : none.slot_inputs) {
    EXPECT_EQ(u.v, 0.0);
    EXPECT_EQ(u.omega, 0.0);
  }
}

TEST(MpcPlanner, APlanPastItsDeadlineSendsTheFeasibleWarmStartUnsolved) {
  // The deadline covers the whole plan: one already past when the plan
  // starts leaves the solver nothing, and the warm start (a rollout, so its
  // dynamics hold exactly; no obstacles) goes out as it is.
  const Deadline past = Deadline::at(Deadline::Clock::time_point{});
  const ReferenceTrajectory circle({ReferenceKind::kCircle, 5.0, 50.0, {}});
  MpcPlanner late(MpcOptions{}, circle), on_time(MpcOptions{}, circle);
  const Pose start{5.0, 0.0, kPi / 2};
  const MpcPlan capped = late.plan(0, start, {}, past);
  EXPECT_EQ(capped.status, MpcStatus::kAcceptedAtCap);
  EXPECT_EQ(capped.solver_status, SlsqpStatus::kTimeCap);
  EXPECT_EQ(capped.evaluations, 0);
  ASSERT_EQ(capped.slot_inputs.size(), 100u);
  // The feed-forward is the only candidate before a first plan that follows
  // the circle; it is held per interval, so the first slot's input is it.
  EXPECT_DOUBLE_EQ(capped.slot_inputs.front().v, circle.inputAt(0.0).v);
  const MpcPlan solved = on_time.plan(0, start, {});
  EXPECT_EQ(solved.status, MpcStatus::kOptimal);
  EXPECT_GT(solved.evaluations, 0);
  // The controller's decision says which one the cap cut short.
  EXPECT_TRUE(decisionFromPlan(0, start, capped).time_capped);
  EXPECT_FALSE(decisionFromPlan(0, start, solved).time_capped);
}

// Parks a robot that stands still `offset_m` beside the goal, facing the
// goal's heading (the sideways offset a unicycle cannot remove by driving),
// with a perfect model and the point scenario's weights; returns the distance
// left after `seconds`, and the heading then in `heading`.
double sidewaysOffsetLeft(double offset_m, double park_align_on_m, double seconds, double* heading) {
  MpcOptions options;
  options.problem.weights.state = {100.0, 100.0, 0.05};
  options.problem.weights.terminal = {500.0, 500.0, 5.0};
  options.problem.weights.input = {0.05, 0.005};
  options.problem.weights.input_rate = {0.05, 0.005};
  options.problem.park_align_on_m = park_align_on_m;
  MpcPlanner planner(options, pointGoal());
  Pose s{1.5, 1.5 - offset_m, 0.0};
  const Slot slots = static_cast<Slot>(std::lround(seconds / options.problem.ts_s));
  for (Slot k = 0; k < slots; ++k) s = stepUnicycle(s, planner.plan(k, s, {}).slot_inputs[0], options.problem.ts_s);
  *heading = s.theta;
  return std::hypot(s.x - 1.5, s.y - 1.5);
}

TEST(MpcPlanner, ParkingAlignmentRemovesASidewaysOffsetAndTurnsBack) {
  double heading = 0.0;
  // Without it the stopped robot is at a stationary point of the cost and stays put.
  EXPECT_GT(sidewaysOffsetLeft(0.012, 0.0, 4.0, &heading), 0.0119);
  // With it the robot turns onto the line to the goal, drives the 12 mm and
  // (within park_align_off_m = 2 mm) turns back to the goal's heading.
  const double left = sidewaysOffsetLeft(0.012, MpcProblemOptions{}.park_align_on_m, 4.0, &heading);
  EXPECT_LT(left, 0.002);
  EXPECT_LT(std::abs(wrapAngle(heading)), 0.05);
}

TEST(MpcPlanner, ParkingAlignmentEngagesWellInsideTheCentimetreCriterion) {
  // The estimate at rest is a few millimetres off the truth, so an offset the
  // robot believes is 6 mm may be over 1 cm in truth: the default threshold
  // must engage there (a 1 cm threshold left it; the robot stays put).
  double heading = 0.0;
  EXPECT_GT(sidewaysOffsetLeft(0.006, 0.010, 4.0, &heading), 0.0059);
  EXPECT_LT(sidewaysOffsetLeft(0.006, MpcProblemOptions{}.park_align_on_m, 4.0, &heading), 0.002);
  EXPECT_LT(std::abs(wrapAngle(heading)), 0.05);
}

}  // namespace
}  // namespace ugv
