// Benchmark of the MPC's per-slot solve on a whole scenario run: prints the
// median, p95, p99 and max of the controller's compute time and the evaluation
// counts. Wall-clock figures are for docs/results.md, never for a test.
//   mpc_solve_bench SCENARIO.yaml [MORE.yaml ...] [key=value ...]
#include <cstdio>
#include <optional>

#include "bench/bench_scenario.hpp"
#include "sim/core/metrics.hpp"
#include "sim/core/simulation.hpp"

int main(int argc, char** argv) {
  int exit_code = 0;
  const std::optional<ugv::ScenarioConfig> scenario = ugv::benchScenario(argc, argv, exit_code);
  if (!scenario) return exit_code;
  const ugv::ScenarioConfig& config = *scenario;
  ugv::Simulation simulation(config);
  const ugv::RunMetrics m = ugv::computeMetrics(ugv::runToEnd(simulation), config);
  std::printf("scenario %s, %ld slots, horizon %d slots in %zu intervals\n", config.name.c_str(), m.slots,
              config.controller.mpc.problem.horizon_slots,
              config.controller.mpc.problem.interval_slots.size());
  std::printf("solve ms: median %.3f  mean %.3f  p95 %.3f  p99 %.3f  max %.3f\n", m.solve_ms.median,
              m.solve_ms.mean, m.solve_ms.p95, m.solve_ms.p99, m.solve_ms.max);
  std::printf("evaluations: median %.0f  p99 %.0f  max %.0f;  fallbacks %ld\n", m.iterations.median,
              m.iterations.p99, m.iterations.max, m.solver_fallbacks);
  return 0;
}
