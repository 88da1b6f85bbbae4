// ugv_sim: runs a whole scenario in one process, slot by slot, and writes
// trajectory.csv, timing.csv, obstacles.csv, predictions.csv, metrics.yaml,
// config.yaml (the effective configuration: `--config config.yaml`
// repeats the run bit for bit) and run.mcap (for Foxglove; unless
// foxglove.mcap is off) to --out. On a terminal it keeps a progress
// line on stderr.
// ugv_sim always runs lock-step: it refuses run.mode realtime (from the files
// or --set) and any --set run.<key> (those keys only steer the distributed
// processes; a scenario file shared with them may still hold run.* keys).
// Exit status: 0 done, 1 runtime failure, 2 configuration or command-line
// error.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <csignal>
#include <vector>

#include "scenario/command_line.hpp"
#include "scenario/config_error.hpp"
#include "scenario/scenario_args.hpp"
#include "sim/core/metrics.hpp"
#include "sim/core/progress_line.hpp"
#include "sim/core/run_outputs.hpp"
#include "sim/core/run_recorder.hpp"
#include "sim/core/simulation.hpp"

namespace {

volatile std::sig_atomic_t g_stop_requested = 0;
void requestStop(int) { g_stop_requested = 1; }

/// Throws ConfigError for a run.* setting ugv_sim would silently ignore.
void refuseDistributedOnlyKeys(const ugv::ScenarioConfig& config, const std::vector<std::string>& overrides) {
  for (const std::string& text : overrides) {
    const std::string key = text.substr(0, text.find('='));
    if (key.rfind("run.", 0) == 0) {
      throw ugv::ConfigError("--set", key, "not a key of ugv_sim: run.* keys steer the distributed processes only");
    }
  }
  if (config.run.mode == ugv::RunMode::kRealtime) {
    throw ugv::ConfigError(config.files.empty() ? std::string("--config") : config.files.back(), "run.mode",
                           "lockstep: ugv_sim has no real-time mode (deploy/run_scenario.sh --mode realtime runs one)");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Single-process reference run of a UGV remote-control scenario"};
  ugv::ScenarioArgs scenario;
  std::string out_dir, log_level = "info";
  ugv::addScenarioOptions(app, scenario)->required();
  app.add_option("--out", out_dir, "Output folder")->required();
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  if (const std::optional<int> status = ugv::parseCommandLine(app, argc, argv)) return *status;
  spdlog::set_level(spdlog::level::from_str(log_level));

  ugv::ScenarioConfig config;
  try {
    config = ugv::loadScenario(scenario);
    refuseDistributedOnlyKeys(config, scenario.overrides);
  } catch (const ugv::ConfigError& e) {
    spdlog::error("config error: {}", e.what());
    return ugv::kConfigErrorExitCode;
  }

  std::signal(SIGINT, requestStop);
  std::signal(SIGTERM, requestStop);
  try {
    ugv::RunOutputs outputs(out_dir, config);
    ugv::RunRecorder recorder(out_dir, config);
    ugv::Simulation simulation(config);
    const ugv::Slot total = config.totalSlots();
    spdlog::info("{}: {} slots, seed {}, controller {} ({} compensation)", config.name, total, config.seed,
                 ugv::toString(config.controller.algorithm),
                 std::string(ugv::toString(config.controller.estimator.compensation)));
    ugv::ProgressLine progress(stderr, config.name, total);
    const std::vector<ugv::TrajectoryRow> rows = ugv::runToEnd(simulation, [&](const ugv::TrajectoryRow& row) {
      outputs.append(row);
      outputs.appendPredictions(row.slot(), simulation.lastPredictedPath());
      recorder.add(row, &simulation.lastDecision());
      progress.update(static_cast<long>(row.slot() + 1));
      return !g_stop_requested;
    });
    progress.finish();
    recorder.finish();
    if (g_stop_requested) spdlog::warn("stopped by signal after {} slots", rows.size());
    const ugv::RunMetrics metrics = ugv::computeMetrics(rows, config);
    outputs.writeMetrics(ugv::metricsYaml(metrics, config));
    spdlog::info("mean position error {:.4f} m, collisions {}, solve median {:.3f} ms p99 {:.3f} ms",
                 metrics.mean_position_error_m, metrics.collisions, metrics.solve_ms.median,
                 metrics.solve_ms.p99);
    spdlog::info("results in {}", out_dir);
  } catch (const std::exception& e) {
    spdlog::error("run failed: {}", e.what());
    return 1;
  }
  return 0;
}
