// The route planner on situations whose answer is known: when a route is
// needed at all, that it keeps clear of every predicted obstacle disc, that
// it takes the way a moving obstacle leaves open, the blending of node
// targets, and bit-for-bit reproducibility, also of a planner whose grids
// held an earlier plan and of a copy, which has none.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/obstacle_motion.hpp"
#include "controller/mpc/guidance/route_planner.hpp"

namespace ugv {
namespace {

constexpr double kSafetyRadius = 0.54;

const ReferenceTrajectory kCircle({ReferenceKind::kCircle, 5.0, 50.0, {}});
const ReferenceTrajectory kEight({ReferenceKind::kEight, 5.0, 50.0, {}});

// The eight's static obstacle 1 and moving obstacle 4 at t = 0 (paper, Experiment 2).
const Obstacle kStaticObstacle1{0, 2.7, 1.7, 0.0, 0.0, 0.5};
const Obstacle kMovingObstacle4{7, 6.5, 3.0, -3.141592653589793, 0.5, 0.15};

TEST(Route, InterpolatesBetweenPointsAndHoldsTheEnds) {
  Route route;
  route.start_time_s = 2.0;
  route.step_s = 0.5;
  route.points = {{0.0, 0.0, 0.0}, {1.0, 2.0, 0.0}, {3.0, 2.0, 0.0}};
  EXPECT_DOUBLE_EQ(route.at(2.25).x, 0.5);
  EXPECT_DOUBLE_EQ(route.at(2.25).y, 1.0);
  EXPECT_DOUBLE_EQ(route.at(2.75).x, 2.0);
  EXPECT_DOUBLE_EQ(route.at(1.0).x, 0.0);
  EXPECT_DOUBLE_EQ(route.at(9.0).x, 3.0);
}

TEST(RoutePlanner, NoRouteOnAFreeReference) {
  RoutePlanner planner({}, kCircle, kSafetyRadius, InputLimits{});
  const Pose on_reference = kCircle.poseAt(1.0);
  EXPECT_FALSE(planner.update(100, 1.0, on_reference, {}).has_value());
  const Pose target = planner.routeTarget(1.5, kCircle.poseAt(1.5));
  EXPECT_EQ(target.x, kCircle.poseAt(1.5).x);
  EXPECT_EQ(planner.replans(), 0);
}

TEST(RoutePlanner, NoRouteWhenNothingMoves) {
  // Point stabilisation: goal at rest, static obstacle on the way, robot far off.
  const ReferenceTrajectory goal({ReferenceKind::kPoint, 5.0, 50.0, {1.5, 1.5, 0.0}});
  RoutePlanner planner({}, goal, kSafetyRadius, InputLimits{});
  EXPECT_FALSE(planner.update(0, 0.0, Pose{0.0, 0.0, 0.0}, {Obstacle{0, 0.5, 0.5, 0.0, 0.0, 0.15}}).has_value());
}

TEST(RoutePlanner, DrivesStraightToAGoalAtFullSpeedAndStaysThere) {
  // 1.5 m from a goal at rest, nothing in the way (one obstacle far off,
  // moving, so that a route is planned). At 1 m/s and 0.3 s a step the
  // nearest reachable point to the goal after n steps is 0.3 n m along the
  // line, so the best route is the straight line, reached after 5 steps.
  const ReferenceTrajectory goal({ReferenceKind::kPoint, 5.0, 50.0, {3.0, 0.0, 0.0}});
  RoutePlanner planner({}, goal, kSafetyRadius, InputLimits{});
  const auto& route = planner.update(0, 0.0, Pose{1.5, 0.0, 0.0}, {Obstacle{0, -20.0, -20.0, 0.0, 0.1, 0.1}});
  ASSERT_TRUE(route.has_value());
  ASSERT_EQ(route->points.size(), 21u);
  for (size_t n = 0; n < route->points.size(); ++n) {
    EXPECT_NEAR(route->points[n].x, std::min(1.5 + 0.3 * n, 3.0), 1e-9) << "step " << n;
    EXPECT_NEAR(route->points[n].y, 0.0, 1e-9) << "step " << n;
  }
}

TEST(RoutePlanner, KeepsEveryPointClearOfThePredictedDiscs) {
  RoutePlannerOptions options;
  RoutePlanner planner(options, kCircle, kSafetyRadius, InputLimits{});
  // A static obstacle on the circle 1.5 s ahead and one crossing it.
  const std::vector<Obstacle> obstacles{{0, kCircle.poseAt(1.5).x, kCircle.poseAt(1.5).y, 0.0, 0.0, 0.2},
                                        {1, 4.0, 4.5, -1.5707963267948966, 0.5, 0.15}};
  const auto& route = planner.update(0, 0.0, kCircle.poseAt(0.0), obstacles);
  ASSERT_TRUE(route.has_value());
  ASSERT_EQ(route->points.size(), 21u);
  for (size_t n = 1; n < route->points.size(); ++n) {
    for (const Obstacle& o : obstacles) {
      const Obstacle p = predictObstacle(o, n * options.step_s);
      EXPECT_GE(std::hypot(route->points[n].x - p.x, route->points[n].y - p.y),
                kSafetyRadius + o.radius + options.margin_m)
          << "step " << n << " obstacle " << o.id;
    }
  }
  // Past the obstacles with 1 m/s against the reference's 0.63 m/s, it ends
  // back on the reference, within a grid cell's half diagonal.
  const Pose end = kCircle.poseAt(6.0);
  EXPECT_LE(std::hypot(route->points.back().x - end.x, route->points.back().y - end.y), 0.071);
}

// On the circle (radius 5, counter-clockwise from (5, 0) at 0.63 m/s) a
// static disc of radius 0.2 sits at angle 0.3 rad, 0.3 m outside the circle,
// reached after 2.4 s. Inflated to 0.74 m (safety radius + its radius +
// the route's margin, 0 by default) it leaves the way inside (radius
// <= 4.56, 0.44 m off the reference) shorter than the way outside (>= 6.04,
// 1.04 m off). A slow obstacle in that inner gap (centre radius 4.4, inflated
// 0.66 m: it covers radii 3.74..5.06) closes it, and the route must go round
// the outside.
const double kPassAngle = 0.3;
const double kInflated = kSafetyRadius + 0.2 + RoutePlannerOptions{}.margin_m;

double routeRadiusPassingTheDisc(const std::vector<Obstacle>& obstacles) {
  RoutePlanner planner({}, kCircle, kSafetyRadius, InputLimits{});
  const auto& route = planner.update(0, 0.0, kCircle.poseAt(0.0), obstacles);
  EXPECT_TRUE(route.has_value());
  if (!route) return 0.0;
  double best = 1e9, radius = 0.0;
  for (const Pose& p : route->points) {
    const double off = std::abs(std::atan2(p.y, p.x) - kPassAngle);
    if (off < best) {
      best = off;
      radius = std::hypot(p.x, p.y);
    }
  }
  return radius;
}

const Obstacle kDiscOutside{0, 5.3 * std::cos(kPassAngle), 5.3 * std::sin(kPassAngle), 0.0, 0.0, 0.2};
const Obstacle kSlowBlockerInside{1, 4.4 * std::cos(kPassAngle), 4.4 * std::sin(kPassAngle), kPassAngle + 1.5707963267948966,
                                  0.02, 0.12};

TEST(RoutePlanner, TakesTheShorterWayRoundAFreeDisc) {
  EXPECT_LT(routeRadiusPassingTheDisc({kDiscOutside}), 5.3 - kInflated);
}

TEST(RoutePlanner, GoesTheLongWayWhenAMovingObstacleClosesTheShortOne) {
  EXPECT_GT(routeRadiusPassingTheDisc({kDiscOutside, kSlowBlockerInside}), 5.3 + kInflated);
}

TEST(RoutePlanner, TargetsBlendInBetweenOneAndTwoDeviations) {
  RoutePlannerOptions options;  // deviation_m = 0.1
  RoutePlanner planner(options, kEight, kSafetyRadius, InputLimits{});
  // Off the reference by 0.5 m: a route is planned from there.
  const Pose robot{kEight.poseAt(0.0).x, kEight.poseAt(0.0).y - 0.5, 0.0};
  const auto& route = planner.update(0, 0.0, robot, {kMovingObstacle4});
  ASSERT_TRUE(route.has_value());
  const Pose far_off{robot.x + 0.5, robot.y, 0.0};       // 0.5 m from the route's start
  const Pose near_off{robot.x + 0.15, robot.y, 0.3};     // 0.15 m: halfway blend
  const Pose close{robot.x + 0.05, robot.y, 0.0};        // within one deviation: untouched
  EXPECT_DOUBLE_EQ(planner.routeTarget(0.0, far_off).x, robot.x);
  EXPECT_NEAR(planner.routeTarget(0.0, near_off).x, robot.x + 0.075, 1e-12);
  EXPECT_DOUBLE_EQ(planner.routeTarget(0.0, near_off).theta, 0.3);
  EXPECT_DOUBLE_EQ(planner.routeTarget(0.0, close).x, close.x);
}

TEST(RoutePlanner, ReplansOnlyEveryConfiguredSlotsAndReproducesBitForBit) {
  RoutePlanner a({}, kEight, kSafetyRadius, InputLimits{}), b({}, kEight, kSafetyRadius, InputLimits{});
  const std::vector<Obstacle> obstacles{predictObstacle(kStaticObstacle1, 2.0), predictObstacle(kMovingObstacle4, 2.0)};
  for (Slot k = 200; k < 230; ++k) {
    const double t = k * 0.01;
    const auto& ra = a.update(k, t, kEight.poseAt(t), obstacles);
    const auto& rb = b.update(k, t, kEight.poseAt(t), obstacles);
    ASSERT_TRUE(ra && rb);
    ASSERT_EQ(ra->points.size(), rb->points.size());
    for (size_t n = 0; n < ra->points.size(); ++n) {
      EXPECT_EQ(ra->points[n].x, rb->points[n].x);
      EXPECT_EQ(ra->points[n].y, rb->points[n].y);
    }
  }
  EXPECT_EQ(a.replans(), 3);  // slots 200, 210, 220
}

TEST(RoutePlanner, APlannerThatPlannedBeforePlansAsAFreshOne) {
  // The cost grids are kept between plans; what an earlier plan (another
  // place, other obstacles, a robot off its reference) left in them must not
  // change the next route by a bit.
  RoutePlanner used({}, kEight, kSafetyRadius, InputLimits{}), fresh({}, kEight, kSafetyRadius, InputLimits{});
  const Pose off{kEight.poseAt(0.0).x, kEight.poseAt(0.0).y - 0.5, 0.0};
  ASSERT_TRUE(used.update(0, 0.0, off, {kMovingObstacle4}).has_value());
  const double t = 2.0;
  const std::vector<Obstacle> obstacles{predictObstacle(kStaticObstacle1, t), predictObstacle(kMovingObstacle4, t)};
  const auto& ru = used.update(200, t, kEight.poseAt(t), obstacles);
  const auto& rf = fresh.update(200, t, kEight.poseAt(t), obstacles);
  ASSERT_TRUE(ru && rf);
  EXPECT_EQ(used.replans(), 2);
  ASSERT_EQ(ru->points.size(), rf->points.size());
  for (size_t n = 0; n < ru->points.size(); ++n) {
    EXPECT_EQ(ru->points[n].x, rf->points[n].x);
    EXPECT_EQ(ru->points[n].y, rf->points[n].y);
  }
}

// The path guide's snapshot copies the planner on the slot loop; the copy
// carries the route but not the grids (RoutePlanner::Grids), and sizes its
// own at its first plan. It must go on exactly as the original: the same
// route until the replan, then the same replanned route, bit for bit; so
// must a planner assigned from another.
TEST(RoutePlanner, ACopyCarriesTheRouteAndReplansAsTheOriginal) {
  RoutePlanner original({}, kEight, kSafetyRadius, InputLimits{});
  const double t0 = 2.0;
  const std::vector<Obstacle> obstacles{predictObstacle(kStaticObstacle1, t0), predictObstacle(kMovingObstacle4, t0)};
  ASSERT_TRUE(original.update(200, t0, kEight.poseAt(t0), obstacles).has_value());
  RoutePlanner copy(original);
  RoutePlanner assigned({}, kCircle, kSafetyRadius, InputLimits{});
  assigned = original;
  for (const RoutePlanner* p : {&copy, &assigned}) {
    EXPECT_TRUE(p->active());
    const Pose a = p->routeTarget(t0 + 1.0, kEight.poseAt(t0 + 1.0));
    const Pose b = original.routeTarget(t0 + 1.0, kEight.poseAt(t0 + 1.0));
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
  }
  const double t = 2.1;  // slot 210: each replans
  const std::vector<Obstacle> later{predictObstacle(kStaticObstacle1, t), predictObstacle(kMovingObstacle4, t)};
  const auto& ro = original.update(210, t, kEight.poseAt(t), later);
  for (RoutePlanner* p : {&copy, &assigned}) {
    const auto& rc = p->update(210, t, kEight.poseAt(t), later);
    ASSERT_TRUE(ro && rc);
    EXPECT_EQ(p->replans(), original.replans());
    ASSERT_EQ(rc->points.size(), ro->points.size());
    for (size_t n = 0; n < ro->points.size(); ++n) {
      EXPECT_EQ(rc->points[n].x, ro->points[n].x);
      EXPECT_EQ(rc->points[n].y, ro->points[n].y);
    }
  }
}

TEST(RoutePlanner, PulledTargetStopsWhereTheSegmentToTheReferenceEntersADisc) {
  // Route point (0, 0), reference (2, 0): a disc of radius 0.5 at (1, 0) is
  // entered at x = 0.5; with no disc in the way the target is the reference;
  // a route point inside a disc stays where it is.
  const Pose route_point{0.0, 0.0, 0.0};
  const Pose reference{2.0, 0.0, 0.7};
  const Pose blocked = pulledTarget(route_point, reference, {GuideDisc{0, 1.0, 0.0, 0.5}});
  EXPECT_NEAR(blocked.x, 0.5, 1e-12);
  EXPECT_NEAR(blocked.y, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(blocked.theta, 0.7);
  const Pose free = pulledTarget(route_point, reference, {GuideDisc{0, 1.0, 2.0, 0.5}});
  EXPECT_DOUBLE_EQ(free.x, 2.0);
  const Pose inside = pulledTarget(route_point, reference, {GuideDisc{0, 0.1, 0.0, 0.5}});
  EXPECT_DOUBLE_EQ(inside.x, 0.0);
}

}  // namespace
}  // namespace ugv
