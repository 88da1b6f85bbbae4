// Benchmark of one route plan (controller/mpc/guidance/route_planner.hpp) along a
// scenario: every 0.1 s of the run, a robot on its reference with the
// obstacles where they are then; times each plan the planner decides to make
// and prints the median, p95 and max. Wall-clock figures are for docs/results.md,
// never for a test.
//   route_plan_bench SCENARIO.yaml [MORE.yaml ...] [key=value ...]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <vector>

#include "bench/bench_scenario.hpp"
#include "common/obstacle_motion.hpp"
#include "controller/mpc/guidance/route_planner.hpp"

int main(int argc, char** argv) {
  int exit_code = 0;
  const std::optional<ugv::ScenarioConfig> scenario = ugv::benchScenario(
      argc, argv, "Times the route plans along a scenario, every 0.1 s of the run (median, p95, max).",
      exit_code);
  if (!scenario) return exit_code;
  const ugv::ScenarioConfig& config = *scenario;
  const ugv::ReferenceTrajectory reference(config.reference);
  const ugv::MpcOptions& mpc = config.controller.mpc;
  std::vector<double> plan_ms;
  int instants = 0;
  // One planner for the whole run, as the controller has: its grids are
  // allocated once. The instants are replan_every_slots or more apart, so
  // it plans at each one that needs a route.
  ugv::RoutePlanner planner(mpc.guidance.route, reference, mpc.problem.safety_radius, mpc.limits);
  for (double t = 0.0; t < config.duration_s; t += 0.1, ++instants) {
    std::vector<ugv::Obstacle> now;
    for (const ugv::Obstacle& o : config.obstacles) now.push_back(ugv::predictObstacle(o, t));
    const long replans_before = planner.replans();
    const auto start = std::chrono::steady_clock::now();
    planner.update(static_cast<ugv::Slot>(instants) * (mpc.guidance.route.replan_every_slots + 1), t,
                   reference.poseAt(t), now);
    const auto stop = std::chrono::steady_clock::now();
    if (planner.replans() > replans_before) {
      plan_ms.push_back(std::chrono::duration<double, std::milli>(stop - start).count());
    }
  }
  if (plan_ms.empty()) {
    std::printf("no route needed at any of %d instants\n", instants);
    return 0;
  }
  std::sort(plan_ms.begin(), plan_ms.end());
  const auto at = [&](double q) { return plan_ms[static_cast<size_t>(q * (plan_ms.size() - 1))]; };
  std::printf("route plans needed at %zu of %d instants; plan ms: median %.3f  p95 %.3f  max %.3f\n",
              plan_ms.size(), instants, at(0.5), at(0.95), plan_ms.back());
  return 0;
}
