// Benchmark of the MPC's per-slot solve on a whole scenario run: prints the
// median, p95, p99 and max of the controller's compute time and the evaluation
// counts. Wall-clock figures are for docs/results.md, never for a test.
//
// The compute time is wall clock (as timing.csv's compute_ms), so on a busy
// host it includes the time the process waited for a core. The second line,
// the CPU time the thread spent on each whole slot (plant and channel
// included, a few microseconds), leaves that wait out: where the two differ,
// the host was busy. The path guide's rollouts and window solves run on its
// planner thread: the solve time of a slot that waits for one (lock-step, at
// its due slot) includes the wait, the slot's CPU time does not; the guide's
// line gives the planner thread's own time per plan. The line "without the
// wait" takes that wait (timing.csv's guide_wait_ms) out of each slot's
// solve time: it is the solve a real-time slot pays, where nothing waits.
//   mpc_solve_bench SCENARIO.yaml [MORE.yaml ...] [key=value ...]
#include <string>
#include <time.h>

#include <cstdio>
#include <optional>
#include <vector>

#include "bench/bench_scenario.hpp"
#include "sim/core/metrics.hpp"
#include "sim/core/simulation.hpp"

namespace {

double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

}  // namespace

int main(int argc, char** argv) {
  int exit_code = 0;
  const std::optional<ugv::ScenarioConfig> scenario = ugv::benchScenario(
      argc, argv,
      "Times the MPC's per-slot solve over a whole scenario run (median, p95, p99, max) and prints the "
      "evaluation counts.",
      exit_code);
  if (!scenario) return exit_code;
  const ugv::ScenarioConfig& config = *scenario;
  ugv::Simulation simulation(config);
  // Each slot's CPU time runs from one row to the next; runToEnd reserves
  // its rows, and these are reserved too, so no slot pays for growing them.
  std::vector<double> slot_cpu_ms;
  slot_cpu_ms.reserve(static_cast<std::size_t>(config.totalSlots()));
  double last = threadCpuMs();
  const std::vector<ugv::TrajectoryRow> rows = ugv::runToEnd(simulation, [&](const ugv::TrajectoryRow&) {
    const double now = threadCpuMs();
    slot_cpu_ms.push_back(now - last);
    last = now;
    return true;
  });
  const ugv::RunMetrics m = ugv::computeMetrics(rows, config);
  const ugv::Percentiles cpu = ugv::percentiles(slot_cpu_ms);
  const ugv::MpcOptions& mpc = config.controller.mpc;
  const std::vector<int> guided = ugv::plannedShootingGrid(mpc), own = ugv::ownShootingGrid(mpc);
  std::string grids = std::to_string(guided.size()) + " intervals";
  if (guided != own && mpc.guidance.path.interval_slots_in_windows_only) {
    grids += " with a path window in force, " + std::to_string(own.size()) + " elsewhere";
  }
  std::printf("scenario %s, %ld slots, horizon %d slots in %s\n", config.name.c_str(), m.slots,
              mpc.problem.horizon_slots, grids.c_str());
  std::printf("solve ms: median %.3f  mean %.3f  p95 %.3f  p99 %.3f  max %.3f\n", m.solve_ms.median,
              m.solve_ms.mean, m.solve_ms.p95, m.solve_ms.p99, m.solve_ms.max);
  // The solve proper: each slot's compute time less what it waited for a
  // planner-thread plan at its due slot (lock-step's rule; real time does not wait).
  std::vector<double> solve_only_ms;
  double waited_ms = 0.0;
  long waits = 0;
  solve_only_ms.reserve(rows.size());
  for (const ugv::TrajectoryRow& row : rows) {
    solve_only_ms.push_back(row.controller.compute_ms - row.controller.guide_wait_ms);
    waited_ms += row.controller.guide_wait_ms;
    waits += row.controller.guide_wait_ms > 0.0;
  }
  const ugv::Percentiles solve = ugv::percentiles(solve_only_ms);
  std::printf("solve ms without the wait for the planner thread: median %.3f  mean %.3f  p95 %.3f  p99 %.3f  max %.3f\n",
              solve.median, solve.mean, solve.p95, solve.p99, solve.max);
  std::printf("lock-step waits for the planner thread: %ld slots, %.0f ms in all\n", waits, waited_ms);
  std::printf("slot cpu ms: median %.3f  mean %.3f  p95 %.3f  p99 %.3f  max %.3f\n", cpu.median, cpu.mean, cpu.p95,
              cpu.p99, cpu.max);
  std::printf("evaluations: median %.0f  p99 %.0f  max %.0f;  fallbacks %ld\n", m.iterations.median,
              m.iterations.p99, m.iterations.max, m.solver_fallbacks);
  const ugv::GuideMetrics& g = m.guide;
  std::printf("path guide: %ld looks, %ld windows adopted, %ld dropped, %ld infeasible; planner thread ms per "
              "plan: median %.0f  p99 %.0f  max %.0f\n",
              g.asked, g.adopted, g.dropped, g.infeasible, g.planner_ms.median, g.planner_ms.p99, g.planner_ms.max);
  return 0;
}
