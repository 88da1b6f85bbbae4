// The window solver on problems whose answer is known: on its reference it
// stays there; round a disc it keeps the disc's radius at every slot, on
// the side it started on, ends where it must and costs less than its start;
// an end state it cannot reach is reported infeasible, not hidden.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/unicycle.hpp"
#include "controller/mpc/guidance/path_window.hpp"

namespace ugv {
namespace {

constexpr double kTs = 0.01;

// A straight reference along +x at `speed` from the origin, `steps` slots.
PathWindowProblem straightLine(int steps, double speed) {
  PathWindowProblem p;
  p.ts_s = kTs;
  p.start = Pose{0.0, 0.0, 0.0};
  for (int m = 1; m <= steps; ++m) {
    p.reference.push_back(Pose{speed * m * kTs, 0.0, 0.0});
    p.discs.emplace_back();
    p.initial.push_back(Input{speed, 0.0});
  }
  p.end = p.reference.back();
  return p;
}

double summedDistance(const std::vector<Pose>& states, const std::vector<Pose>& reference) {
  double sum = 0.0;
  for (size_t m = 0; m < states.size(); ++m) {
    sum += std::hypot(states[m].x - reference[m].x, states[m].y - reference[m].y);
  }
  return sum;
}

TEST(PathWindow, RollOutIsThePlantsEulerStep) {
  const std::vector<Input> inputs{{1.0, 0.5}, {0.5, -1.0}, {0.0, 2.0}};
  const std::vector<Pose> states = rollOut(Pose{1.0, 2.0, 0.3}, inputs, kTs);
  Pose s{1.0, 2.0, 0.3};
  ASSERT_EQ(states.size(), 3u);
  for (size_t m = 0; m < inputs.size(); ++m) {
    s = stepUnicycle(s, inputs[m], kTs);
    EXPECT_EQ(states[m].x, s.x);
    EXPECT_EQ(states[m].y, s.y);
    EXPECT_EQ(states[m].theta, s.theta);
  }
}

TEST(PathWindow, StaysOnAFreeReference) {
  const PathWindowProblem p = straightLine(200, 0.5);
  const PathWindowResult r = solvePathWindow(p);
  ASSERT_TRUE(r.feasible) << r.worst_violation;
  EXPECT_LE(r.cost_m, r.initial_cost_m + 1e-9);
  EXPECT_LT(summedDistance(r.states, p.reference), 1e-3);
}

// Reference through a disc of radius `radius` at (0.75, 0). The start is an
// S detour above it: heading +w, -w, -w, +w for a quarter of the window
// each, which peaks about 0.34 m up at mid-window and comes back to y = 0
// with heading 0.
PathWindowProblem detourRoundADisc(double radius) {
  const int steps = 300;
  PathWindowProblem p = straightLine(steps, 0.5);
  const double w = 1.0 / (0.25 * steps * kTs);
  for (int m = 0; m < steps; ++m) {
    const int quarter = 4 * m / steps;
    p.initial[m].omega = (quarter == 0 || quarter == 3) ? w : -w;
  }
  for (auto& discs : p.discs) discs.push_back(GuideDisc{3, 0.75, 0.0, radius});
  p.end = rollOut(p.start, p.initial, kTs).back();
  return p;
}

double leastClearance(const PathWindowResult& r, const GuideDisc& disc) {
  double least = HUGE_VAL;
  for (const Pose& s : r.states) least = std::min(least, std::hypot(s.x - disc.x, s.y - disc.y) - disc.radius);
  return least;
}

TEST(PathWindow, GoesRoundADiscOnItsStartingSideAndCostsLess) {
  const PathWindowProblem p = detourRoundADisc(0.2);
  const int steps = p.steps();
  const GuideDisc disc = p.discs[0][0];
  for (const Pose& s : rollOut(p.start, p.initial, kTs)) {
    ASSERT_GE(std::hypot(s.x - disc.x, s.y - disc.y), disc.radius);
  }

  const PathWindowResult r = solvePathWindow(p);
  ASSERT_TRUE(r.feasible) << r.worst_violation;
  ASSERT_EQ(r.states.size(), static_cast<size_t>(steps));
  EXPECT_LT(r.cost_m, 0.8 * r.initial_cost_m);
  // The cost smooths |error| by at most smoothing_m a slot.
  EXPECT_NEAR(r.cost_m, summedDistance(r.states, p.reference), steps * PathWindowOptions{}.smoothing_m);
  const std::vector<Pose> replayed = rollOut(p.start, r.inputs, kTs);
  for (int m = 0; m < steps; ++m) {
    EXPECT_EQ(replayed[m].x, r.states[m].x);
    EXPECT_GE(std::hypot(r.states[m].x - disc.x, r.states[m].y - disc.y), disc.radius - 1e-5) << m;
    EXPECT_LE(std::abs(r.inputs[m].v), InputLimits{}.max_speed);
    EXPECT_LE(std::abs(r.inputs[m].omega), InputLimits{}.max_yaw_rate);
    // Inputs are held over blocks of block_slots.
    if (m % PathWindowOptions{}.block_slots != 0) {
      EXPECT_EQ(r.inputs[m].v, r.inputs[m - 1].v);
      EXPECT_EQ(r.inputs[m].omega, r.inputs[m - 1].omega);
    }
    // Over the disc, on the side it started on.
    if (std::abs(r.states[m].x - disc.x) < 0.05) {
      EXPECT_GT(r.states[m].y, 0.19);
    }
  }
  EXPECT_NEAR(r.states.back().x, p.end.x, 1e-5);
  EXPECT_NEAR(r.states.back().y, p.end.y, 1e-5);
  EXPECT_NEAR(r.states.back().theta, p.end.theta, 1e-5);
}

TEST(PathWindow, AFeasibleStartItsBlocksHoldExactlyIsImprovedOn) {
  // The detour's start turns every 75 slots, so blocks of 5, 15 or 25 slots
  // hold it exactly: the solve starts at a feasible point. NLopt hands back
  // the cheapest point within its constraint tolerance, and with one below
  // what SLSQP's iterates reach it handed back that start unchanged.
  const PathWindowProblem p = detourRoundADisc(0.2);
  for (const int block_slots : {5, 15, 25}) {
    PathWindowOptions whole_blocks;
    whole_blocks.block_slots = block_slots;
    const PathWindowResult r = solvePathWindow(p, whole_blocks);
    ASSERT_TRUE(r.feasible) << block_slots << ": " << r.worst_violation;
    EXPECT_NEAR(r.initial_cost_m, summedDistance(rollOut(p.start, p.initial, kTs), p.reference),
                p.steps() * whole_blocks.smoothing_m)
        << block_slots;  // the start is the detour itself
    EXPECT_LT(r.cost_m, 0.8 * r.initial_cost_m) << block_slots;
  }
}

TEST(PathWindow, ConstraintsEveryFewSlotsKeepEverySlotClearAtLittleCost) {
  // Constraints posted every `stride` slots on a widened disc: every slot
  // still clears the disc (the widening covers the bow between samples, and
  // a breach would get its own constraint). Round discs of the guide's size
  // (0.2 m and up) 5 slots widen by 2.3 mm or less, which adds under 2 % to
  // the summed distance; small discs widen more ((V T)^2 / 8R), and 25
  // slots by centimetres.
  for (const double radius : {0.05, 0.1, 0.2, 0.25}) {
    const PathWindowProblem p = detourRoundADisc(radius);
    PathWindowOptions every_slot;
    every_slot.constraint_stride_slots = 1;
    const PathWindowResult exact = solvePathWindow(p, every_slot);
    ASSERT_TRUE(exact.feasible) << radius;
    for (const int stride : {5, 10, 25}) {
      PathWindowOptions strided;
      strided.constraint_stride_slots = stride;
      const PathWindowResult r = solvePathWindow(p, strided);
      ASSERT_TRUE(r.feasible) << radius << " " << stride << ": " << r.worst_violation;
      EXPECT_GE(leastClearance(r, p.discs[0][0]), -strided.feasibility_tolerance) << radius << " " << stride;
      EXPECT_LT(r.cost_m, r.initial_cost_m) << radius << " " << stride;
      if (stride == 5 && radius >= 0.2) {
        EXPECT_LT(r.cost_m, 1.02 * exact.cost_m) << radius;
      }
    }
  }
}

TEST(PathWindow, AnUnreachableEndIsInfeasible) {
  // 1 s at most 1 m/s cannot reach 3 m.
  PathWindowProblem p = straightLine(100, 0.5);
  p.end = Pose{3.0, 0.0, 0.0};
  const PathWindowResult r = solvePathWindow(p);
  EXPECT_FALSE(r.feasible);
  EXPECT_GT(r.worst_violation, 1.0);
}

TEST(PathWindow, AMalformedProblemIsInfeasible) {
  PathWindowProblem p = straightLine(10, 0.5);
  p.initial.pop_back();
  const PathWindowResult r = solvePathWindow(p);
  EXPECT_FALSE(r.feasible);
  EXPECT_TRUE(r.states.empty());
}

}  // namespace
}  // namespace ugv
