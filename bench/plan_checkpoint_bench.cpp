// Benchmark of the real-time controller's per-slot plan checkpoint
// (controller/estimation/rejoin_prior.hpp, written by ugv_controller after
// the slot's packet is out): formats a checkpoint with the scenario's
// horizon and writes it atomically, 2000 times, into the system's temporary
// folder, and prints the median, p99 and max. Wall-clock figures are for the
// docs, never for a test.
//   plan_checkpoint_bench SCENARIO.yaml [MORE.yaml ...] [key=value ...]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <vector>

#include "bench/bench_scenario.hpp"
#include "common/atomic_file.hpp"
#include "controller/estimation/rejoin_prior.hpp"

int main(int argc, char** argv) {
  int exit_code = 0;
  const std::optional<ugv::ScenarioConfig> scenario = ugv::benchScenario(
      argc, argv, "Times the real-time controller's per-slot plan checkpoint write (median, p99, max).", exit_code);
  if (!scenario) return exit_code;
  ugv::PlanCheckpoint checkpoint;
  checkpoint.run_id = 0x0123456789abcdefu;
  checkpoint.estimate = ugv::Pose{1.0 / 3.0, 2.0 / 3.0, 0.5};
  checkpoint.covariance = {1e-4, 1e-6, 2e-6, 1e-6, 1e-4, 3e-6, 2e-6, 3e-6, 1e-4};
  for (int i = 0; i < scenario->controller.mpc.problem.horizon_slots; ++i) {
    checkpoint.plan.push_back(ugv::Input{0.63 + i * 1e-3 / 7.0, 0.126 - i * 1e-4 / 3.0});
  }
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("plan_checkpoint_bench." + std::to_string(::getpid()))).string();
  constexpr int kWrites = 2000;
  std::vector<double> us;
  std::size_t bytes = 0;
  for (int k = 0; k < kWrites; ++k) {
    checkpoint.slot = k;
    const auto start = std::chrono::steady_clock::now();
    const std::string text = ugv::formatPlanCheckpoint(checkpoint);
    ugv::writeFileAtomically(path, text);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
    bytes = text.size();
  }
  std::filesystem::remove(path);
  std::sort(us.begin(), us.end());
  std::printf("%d checkpoint writes of %zu bytes (%zu inputs) in %s: us median %.1f  p99 %.1f  max %.1f\n", kWrites,
              bytes, checkpoint.plan.size(), path.c_str(), us[us.size() / 2], us[us.size() * 99 / 100], us.back());
  return 0;
}
