// ugv_merge: joins the per-slot parts a distributed run left in one folder
// (sensor.csv, controller.csv, channel_s2c.csv, channel_c2a.csv,
// actuator.csv; see node/run_parts.hpp) by slot into the outputs of
// ugv_sim, written by the same code (TrajectoryRow, RunOutputs,
// computeMetrics): trajectory.csv, timing.csv, obstacles.csv, metrics.yaml.
// metrics.yaml gets a `dds:` section from the processes' <role>.stats.yaml,
// and for a real-time run a `realtime:` section (deadline misses per
// process, per-hop latencies). In a real-time run controller.csv may lack
// slots (a controller outage before a restart): they are merged as
// controller_status_name "no_controller", holding the last estimate.
//
// The scenario is the run's own config.yaml (every process writes its
// effective configuration there), so nothing has to be repeated; --config,
// --set and --seed replace it, and the run id of what they give must match
// the one the processes recorded. A run that ended
// early is merged up to the last slot every part finished (dds.complete
// false). dds.secure: every process ran with --secure; dds.role_contested:
// a process saw a role claimed twice (node/peers.hpp).
// Exit status: 0 merged, 1 runtime failure (missing or malformed part),
// 2 configuration error (including a run id mismatch).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "scenario/config_error.hpp"
#include "node/csv_part.hpp"
#include "node/node_options.hpp"
#include "node/node_stats.hpp"
#include "node/peers.hpp"
#include "node/realtime_summary.hpp"
#include "node/run_parts.hpp"
#include "sim/core/metrics.hpp"
#include "sim/core/run_outputs.hpp"

namespace ugv {
namespace {

struct Parts {
  std::vector<SensorPart> sensor;
  std::vector<ControllerPart> controller;
  std::vector<S2cPart> s2c;
  std::vector<C2aPart> c2a;
  std::vector<ActuatorPart> actuator;
  bool truncated = false;  ///< some part ended in a partial line

  std::size_t commonSlots() const {
    return std::min({sensor.size(), controller.size(), s2c.size(), c2a.size(), actuator.size()});
  }
};

template <typename Part>
std::vector<Part> read(const std::string& dir, bool& truncated) {
  bool part_truncated = false;
  std::vector<Part> parts = readPart<Part>(dir, &part_truncated);
  truncated |= part_truncated;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].slot != static_cast<Slot>(i)) {
      throw std::runtime_error(dir + "/" + Part::kFile + ": row " + std::to_string(i + 1) + " is slot " +
                               std::to_string(parts[i].slot));
    }
  }
  return parts;
}

/// Real time: controller rows by slot, the slots without a row filled in.
std::vector<ControllerPart> withGaps(const std::string& dir, bool& truncated) {
  std::vector<ControllerPart> rows;
  for (ControllerPart& part : readPart<ControllerPart>(dir, &truncated)) {
    if (part.slot < static_cast<Slot>(rows.size())) {
      throw std::runtime_error(dir + "/" + ControllerPart::kFile + ": slot " + std::to_string(part.slot) +
                               " out of order");
    }
    while (static_cast<Slot>(rows.size()) < part.slot) {
      ControllerPart gap;
      gap.slot = static_cast<Slot>(rows.size());
      if (!rows.empty()) gap.estimate = rows.back().estimate;
      gap.status = -1;
      gap.status_name = "no_controller";
      rows.push_back(gap);
    }
    rows.push_back(std::move(part));
  }
  return rows;
}

Parts readParts(const std::string& dir, bool realtime) {
  Parts p;
  p.sensor = read<SensorPart>(dir, p.truncated);
  p.controller = realtime ? withGaps(dir, p.truncated) : read<ControllerPart>(dir, p.truncated);
  p.s2c = read<S2cPart>(dir, p.truncated);
  p.c2a = read<C2aPart>(dir, p.truncated);
  p.actuator = read<ActuatorPart>(dir, p.truncated);
  return p;
}

/// Slot i of the run: the five parts' records side by side.
TrajectoryRow rowAt(const Parts& p, std::size_t i) {
  const ControllerRecord& c = p.controller[i];
  if (c.meas_slot.has_value() != c.meas_range.has_value() || c.meas_slot.has_value() != c.meas_bearing.has_value()) {
    throw std::runtime_error("controller.csv: partial measurement at slot " + std::to_string(i));
  }
  return TrajectoryRow{p.sensor[i], c, p.s2c[i], p.c2a[i], p.actuator[i]};
}

std::vector<NodeStats> readAllStats(const std::string& dir) {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 11 && name.compare(name.size() - 11, 11, ".stats.yaml") == 0) paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  std::vector<NodeStats> stats;
  for (const std::string& path : paths) stats.push_back(readNodeStats(path));
  return stats;
}

std::string ddsSection(const std::vector<NodeStats>& stats, const std::string& run_id, bool complete,
                       std::size_t slots) {
  long rejected = 0;
  bool contested = false;
  bool secure = !stats.empty();
  for (const NodeStats& s : stats) {
    rejected += totalRejected(s);
    contested = contested || s.role_contested;
    secure = secure && s.secure;
  }
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "dds" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "run_id" << YAML::Value << YAML::DoubleQuoted << run_id;
  out << YAML::Key << "complete" << YAML::Value << complete;
  out << YAML::Key << "slots_merged" << YAML::Value << slots;
  out << YAML::Key << "rejected_packets" << YAML::Value << rejected;
  out << YAML::Key << "secure" << YAML::Value << secure;
  out << YAML::Key << "role_contested" << YAML::Value << contested;
  out << YAML::Key << "processes" << YAML::Value << YAML::BeginMap;
  for (const NodeStats& s : stats) {
    out << YAML::Key << s.role << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "exit_code" << YAML::Value << s.exit_code;
    out << YAML::Key << "outcome" << YAML::Value << YAML::DoubleQuoted << s.outcome;
    out << YAML::Key << "slots" << YAML::Value << s.slots;
    out << YAML::Key << "rejected_packets" << YAML::Value << totalRejected(s);
    out << YAML::Key << "rejected" << YAML::Value << YAML::Flow << YAML::BeginMap;
    for (const auto& [topic, reasons] : s.rejected) {
      out << YAML::Key << topic << YAML::Value << YAML::BeginMap;
      for (const auto& [reason, count] : reasons) out << YAML::Key << reason << YAML::Value << count;
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
    out << YAML::Key << "counters" << YAML::Value << YAML::Flow << YAML::BeginMap;
    for (const auto& [name, count] : s.counters) out << YAML::Key << name << YAML::Value << count;
    out << YAML::EndMap << YAML::EndMap;
  }
  out << YAML::EndMap << YAML::EndMap << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

/// The `realtime:` section: each process's deadline misses and the hop
/// latencies it measured on its inputs.
std::string realtimeSection(const std::vector<NodeStats>& stats, const std::vector<ControllerPart>& controller,
                            const RealtimeVerdict& verdict) {
  YAML::Emitter out;
  out.SetDoublePrecision(4);
  out << YAML::BeginMap << YAML::Key << "realtime" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "degraded" << YAML::Value << verdict.degraded;
  if (verdict.degraded) out << YAML::Key << "degraded_reason" << YAML::Value << YAML::DoubleQuoted << verdict.reason;
  const long gaps = std::count_if(controller.begin(), controller.end(),
                                  [](const ControllerPart& c) { return c.status_name == "no_controller"; });
  out << YAML::Key << "controller_absent_slots" << YAML::Value << gaps;
  for (const char* figure : {"deadline_misses", "deadline_miss_fraction"}) {
    out << YAML::Key << figure << YAML::Value << YAML::Flow << YAML::BeginMap;
    for (const NodeStats& s : stats) {
      if (s.figures.count(figure) != 0) out << YAML::Key << s.role << YAML::Value << s.figures.at(figure);
    }
    out << YAML::EndMap;
  }
  out << YAML::Key << "link_budget_ms" << YAML::Value << YAML::BeginMap;
  for (const char* path : {"sensor_to_controller", "controller_to_actuator", "actuator_to_plant"}) {
    const std::string need = std::string("link_budget_") + path + "_ms";
    const std::string allowed = std::string("link_budget_") + path + "_allowed_ms";
    for (const NodeStats& s : stats) {
      if (s.figures.count(need) == 0) continue;
      out << YAML::Key << path << YAML::Value << YAML::Flow << YAML::BeginMap;
      out << YAML::Key << "need" << YAML::Value << s.figures.at(need);
      out << YAML::Key << "allowed" << YAML::Value << s.figures.at(allowed);
      out << YAML::Key << "measured_by" << YAML::Value << s.role << YAML::EndMap;
      break;
    }
  }
  out << YAML::EndMap;
  out << YAML::Key << "hop_latency_ms" << YAML::Value << YAML::BeginMap;
  for (Duty producer : {Duty::kSensor, Duty::kS2cLink, Duty::kController, Duty::kC2aLink, Duty::kActuator}) {
    const std::string hop = hopFrom(producer);
    for (const NodeStats& s : stats) {
      if (s.figures.count(hop + "_samples") == 0) continue;
      out << YAML::Key << hop << YAML::Value << YAML::Flow << YAML::BeginMap;
      for (const char* q : {"median", "p99", "max"}) {
        out << YAML::Key << q << YAML::Value << s.figures.at(hop + "_latency_ms_" + q);
      }
      out << YAML::Key << "samples" << YAML::Value << static_cast<long>(s.figures.at(hop + "_samples"));
      out << YAML::Key << "network_dropped" << YAML::Value << static_cast<long>(s.figures.at(hop + "_network_dropped"));
      out << YAML::Key << "network_late" << YAML::Value << static_cast<long>(s.figures.at(hop + "_network_late"));
      out << YAML::EndMap;
    }
  }
  out << YAML::EndMap << YAML::EndMap << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

int merge(ScenarioArgs args, const std::string& run_dir) {
  ScenarioConfig config;
  std::string run_id;
  try {
    if (args.config_files.empty()) {
      const std::string recorded = (std::filesystem::path(run_dir) / kEffectiveConfigFile).string();
      if (!std::filesystem::is_regular_file(recorded)) {
        throw ConfigError(recorded, "", "no configuration in the run folder: give the scenario with --config");
      }
      args.config_files.push_back(recorded);
    }
    config = loadScenario(args);
    run_id = runIdText(scenarioRunId(config));
  } catch (const ConfigError& e) {
    spdlog::error("config error: {}", e.what());
    return kConfigErrorExitCode;
  }
  const bool realtime = config.run.mode == RunMode::kRealtime;
  const Parts parts = readParts(run_dir, realtime);
  const std::vector<NodeStats> stats = readAllStats(run_dir);
  for (const NodeStats& s : stats) {
    if (s.run_id != run_id) {
      spdlog::error("{}/{} is of run {}, but this scenario (with these --config, --set and --seed) is run {}", run_dir,
                    statsFileName(s.role), s.run_id, run_id);
      return kConfigErrorExitCode;
    }
  }
  const std::size_t slots = parts.commonSlots();
  const bool complete = slots == static_cast<std::size_t>(config.totalSlots()) && !parts.truncated;
  RunOutputs outputs(run_dir, config);
  std::vector<TrajectoryRow> rows;
  for (std::size_t i = 0; i < slots; ++i) {
    rows.push_back(rowAt(parts, i));
    outputs.append(rows.back());
  }
  RunMetrics metrics = computeMetrics(rows, config);
  const RealtimeVerdict verdict = judgeRealtime(stats, config.run.max_deadline_miss_fraction);
  if (realtime) {
    for (auto [link, producer] : {std::pair{&metrics.sensor_to_controller, Duty::kSensor},
                                  std::pair{&metrics.controller_to_actuator, Duty::kController}}) {
      const LinkNetwork network = linkNetwork(stats, producer);
      link->network_dropped = network.dropped;
      link->network_late_slots = network.late;
    }
    if (verdict.degraded) spdlog::warn("degraded real-time run: {}", verdict.reason);
  }
  outputs.writeMetrics(metricsYaml(metrics, config) + ddsSection(stats, run_id, complete, slots) +
                       (realtime ? realtimeSection(stats, parts.controller, verdict) : ""));
  if (!complete) spdlog::warn("incomplete run: merged {} of {} slots", slots, config.totalSlots());
  for (const NodeStats& s : stats) {
    if (s.role_contested) spdlog::warn("the {} saw its role or a peer's contested: {}", s.role, s.outcome);
  }
  spdlog::info("merged {} slots of run {} in {}: mean position error {:.4f} m, collisions {}", slots, run_id,
               run_dir, metrics.mean_position_error_m, metrics.collisions);
  return 0;
}

}  // namespace
}  // namespace ugv

int main(int argc, char** argv) {
  CLI::App app{"Merges the per-process parts of a distributed UGV run into trajectory.csv, timing.csv, "
               "obstacles.csv and metrics.yaml"};
  ugv::ScenarioArgs args;
  std::string run_dir, log_level = "info";
  ugv::addScenarioOptions(app, args);
  app.add_option("--run", run_dir, "Folder holding the run's parts; the outputs are written there")->required();
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::from_str(log_level));
  try {
    return ugv::merge(args, run_dir);
  } catch (const std::exception& e) {
    spdlog::error("merge failed: {}", e.what());
    return 1;
  }
}
