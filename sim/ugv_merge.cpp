// ugv_merge: joins the per-slot parts a distributed run left in one folder
// (sensor.csv, controller.csv, channel_s2c.csv, channel_c2a.csv,
// actuator.csv; see node/run_parts.hpp) by slot into the outputs of
// ugv_sim, written by the same code (TrajectoryRow, RunOutputs,
// computeMetrics): trajectory.csv, timing.csv, obstacles.csv, metrics.yaml,
// and run.mcap (sim/core/run_recorder.hpp; unless foxglove.mcap is off).
// metrics.yaml gets a `dds:` section from the processes' stats files, and
// for a real-time run a `realtime:` section (deadline misses per process,
// per-hop latencies, controller absent and held slots).
//
// A restarted process leaves its rows in a file of its own incarnation
// (node/incarnation.hpp); each part's incarnations are joined by slot
// (node/part_history.hpp), dds.restarts lists where they start and dds.gaps
// the slot ranges a part lacks. Lock-step: the slots merged are those every
// part holds from slot 0 on, each exactly ugv_sim's, so an interrupted run
// merges to a prefix of ugv_sim's trajectory.csv. Real time: every slot the
// plant wrote, with the rows of an absent controller, channel or actuator
// filled in (rowAt()).
//
// The scenario is the run's own config.yaml (every process writes its
// effective configuration there), so nothing has to be repeated; --config,
// --set and --seed replace it, and the run id of what they give must match
// the one the processes recorded. dds.secure: every process ran with
// --secure; dds.role_contested: a process saw a role claimed twice
// (node/peers.hpp).
// Exit status: 0 merged (dds.complete says whether the whole run),
// 1 runtime failure (malformed part), 2 configuration or command-line error
// (including a run id mismatch), 10 no slot merged (a part missing or
// without slot 0), 11 conflicting parts (two incarnations disagree on a slot).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "scenario/command_line.hpp"
#include "scenario/config_error.hpp"
#include "node/csv_part.hpp"
#include "node/node_options.hpp"
#include "node/node_stats.hpp"
#include "node/part_history.hpp"
#include "node/peers.hpp"
#include "node/realtime_summary.hpp"
#include "node/run_parts.hpp"
#include "sim/core/metrics.hpp"
#include "sim/core/run_outputs.hpp"
#include "sim/core/run_recorder.hpp"

namespace ugv {
namespace {

/// Exit statuses beyond 0 merged, 1 runtime failure, 2 configuration error.
constexpr int kMergeExitNothing = 10;   ///< no slot could be merged
constexpr int kMergeExitConflict = 11;  ///< two incarnations disagree on a slot

struct Parts {
  PartHistory<SensorPart> sensor;
  PartHistory<ControllerPart> controller;
  PartHistory<S2cPart> s2c;
  PartHistory<C2aPart> c2a;
  PartHistory<ActuatorPart> actuator;

  bool truncated() const {
    return sensor.truncated || controller.truncated || s2c.truncated || c2a.truncated || actuator.truncated;
  }
  /// Calls f(name, history) for each part, named by its file's stem.
  template <typename F>
  void forEach(F&& f) const {
    f("sensor", sensor);
    f("controller", controller);
    f("channel_s2c", s2c);
    f("channel_c2a", c2a);
    f("actuator", actuator);
  }
  /// Slots merged: lock-step, the prefix every part holds (each of its
  /// slots is then exactly ugv_sim's); real time, the plant's prefix (the
  /// plant cannot rejoin), other parts' gaps filled in (below).
  Slot mergeable(bool realtime) const {
    if (realtime) return sensor.prefix();
    return std::min({sensor.prefix(), controller.prefix(), s2c.prefix(), c2a.prefix(), actuator.prefix()});
  }
  /// One past the last slot any part holds.
  Slot seen() const {
    Slot end = 0;
    forEach([&](const char*, const auto& history) {
      if (!history.rows.empty()) end = std::max(end, history.rows.rbegin()->first + 1);
    });
    return end;
  }
};

Parts readParts(const std::string& dir) {
  Parts p;
  p.sensor = readPartHistory<SensorPart>(dir);
  p.controller = readPartHistory<ControllerPart>(dir);
  p.s2c = readPartHistory<S2cPart>(dir);
  p.c2a = readPartHistory<C2aPart>(dir);
  p.actuator = readPartHistory<ActuatorPart>(dir);
  return p;
}

/// Part's row of slot k: the one its process wrote, or, where it wrote none
/// (real time: it was dead), what the slot was without it (`absent`).
template <typename Part, typename Absent>
Part rowOrGap(const PartHistory<Part>& history, Slot k, Absent absent) {
  if (const Part* row = history.at(k)) return *row;
  Part gap;
  gap.slot = k;
  absent(gap);
  return gap;
}

/// Slot k of the run: the five parts' records side by side. No controller:
/// the last estimate held, status no_controller (`previous`: the row of
/// slot k - 1). No channel: the packet of the slot lost, nothing delivered.
/// No actuator: counted as a safe stop (the plant's row says what it
/// applied without an input: its last one up to its command timeout, then a
/// stop).
TrajectoryRow rowAt(const Parts& p, Slot k, const ControllerRecord* previous) {
  const ControllerPart c = rowOrGap(p.controller, k, [&](ControllerPart& gap) {
    if (previous != nullptr) gap.estimate = previous->estimate;
    gap.status = -1;
    gap.status_name = "no_controller";
  });
  if (c.meas_slot.has_value() != c.meas_range.has_value() || c.meas_slot.has_value() != c.meas_bearing.has_value()) {
    throw std::runtime_error("controller.csv: partial measurement at slot " + std::to_string(k));
  }
  const auto lost = [](LinkRecord& gap) { gap.dropped = true; };
  return TrajectoryRow{*p.sensor.at(k), c, rowOrGap(p.s2c, k, lost), rowOrGap(p.c2a, k, lost),
                       rowOrGap(p.actuator, k, [](ActuatorRecord& gap) { gap.buffer_exhausted = true; })};
}

std::vector<NodeStats> readAllStats(const std::string& dir) {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 11 && name.compare(name.size() - 11, 11, ".stats.yaml") == 0) paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  std::vector<NodeStats> stats;
  for (const std::string& path : paths) {
    if (std::filesystem::file_size(path) == 0) {
      spdlog::warn("{} is empty (its process died as it started); left out", path);
      continue;
    }
    stats.push_back(readNodeStats(path));
  }
  return stats;
}

void emitRanges(YAML::Emitter& out, const SlotRanges& ranges) {
  out << YAML::Flow << YAML::BeginSeq;
  for (const auto& [first, last] : ranges) out << YAML::Flow << YAML::BeginSeq << first << last << YAML::EndSeq;
  out << YAML::EndSeq;
}

std::string ddsSection(const std::vector<NodeStats>& stats, const std::string& run_id, bool complete,
                       std::size_t slots, const Parts& parts, const std::vector<PartAbsence>& absences) {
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
  // Slots a part lacks up to the last slot any part holds (`absences`), and
  // the slots at which a restarted process (incarnation > 1) wrote its first row.
  out << YAML::Key << "gaps" << YAML::Value << YAML::BeginMap;
  for (const PartAbsence& absence : absences) {
    out << YAML::Key << absence.part << YAML::Value;
    emitRanges(out, absence.slots);
  }
  out << YAML::EndMap;
  out << YAML::Key << "restarts" << YAML::Value << YAML::BeginMap;
  parts.forEach([&](const char* name, const auto& history) {
    out << YAML::Key << name << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& [incarnation, first] : history.starts) {
      if (incarnation > 1) out << first;
    }
    out << YAML::EndSeq;
  });
  out << YAML::EndMap;
  out << YAML::Key << "rejected_packets" << YAML::Value << rejected;
  out << YAML::Key << "secure" << YAML::Value << secure;
  out << YAML::Key << "role_contested" << YAML::Value << contested;
  out << YAML::Key << "processes" << YAML::Value << YAML::BeginMap;
  for (const NodeStats& s : stats) {
    out << YAML::Key << processName(s) << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "exit_code" << YAML::Value << s.exit_code;
    out << YAML::Key << "first_slot" << YAML::Value << s.first_slot;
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
std::string realtimeSection(const std::vector<NodeStats>& stats, const std::vector<ControllerRecord>& controller,
                            const RealtimeVerdict& verdict) {
  YAML::Emitter out;
  out.SetDoublePrecision(4);
  out << YAML::BeginMap << YAML::Key << "realtime" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "degraded" << YAML::Value << verdict.degraded;
  if (verdict.degraded) out << YAML::Key << "degraded_reason" << YAML::Value << YAML::DoubleQuoted << verdict.reason;
  const auto count = [&](const char* status) {
    return std::count_if(controller.begin(), controller.end(),
                         [&](const ControllerRecord& c) { return c.status_name == status; });
  };
  out << YAML::Key << "controller_absent_slots" << YAML::Value << count("no_controller");
  out << YAML::Key << "controller_held_slots" << YAML::Value << count(kHeldStatusName);
  for (const char* figure : {"deadline_misses", "deadline_miss_fraction"}) {
    out << YAML::Key << figure << YAML::Value << YAML::Flow << YAML::BeginMap;
    for (const NodeStats& s : stats) {
      if (s.figures.count(figure) != 0) out << YAML::Key << processName(s) << YAML::Value << s.figures.at(figure);
    }
    out << YAML::EndMap;
  }
  // Which slots missed, and when slot 0 began, so that a miss can be laid
  // beside what the host recorded then (deploy/experiments/host_probe.py).
  const auto with_epoch = std::find_if(stats.begin(), stats.end(), [](const NodeStats& s) { return s.epoch_ns != 0; });
  out << YAML::Key << "epoch_ns" << YAML::Value << (with_epoch == stats.end() ? 0 : with_epoch->epoch_ns);
  out << YAML::Key << "missed_slots" << YAML::Value << YAML::BeginMap;
  for (const NodeStats& s : stats) {
    if (!s.figures.empty()) out << YAML::Key << processName(s) << YAML::Value << YAML::Flow << s.missed_slots;
  }
  out << YAML::EndMap;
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
      out << YAML::Key << "late" << YAML::Value << static_cast<long>(s.figures.at(hop + "_late"));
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
  const std::vector<NodeStats> stats = readAllStats(run_dir);
  for (const NodeStats& s : stats) {
    if (s.run_id != run_id) {
      spdlog::error("{}/{} is of run {}, but this scenario (with these --config, --set and --seed) is run {}", run_dir,
                    incarnationFile(statsFileName(s.role), s.incarnation), s.run_id, run_id);
      return kConfigErrorExitCode;
    }
  }
  Parts parts;
  try {
    parts = readParts(run_dir);
  } catch (const PartConflict& e) {
    spdlog::error("conflicting parts: {}", e.what());
    return kMergeExitConflict;
  }
  const Slot slots = parts.mergeable(realtime);
  const bool complete = slots == config.totalSlots() && !parts.truncated() && parts.seen() == slots;
  RunOutputs outputs(run_dir, config);
  RunRecorder recorder(run_dir, config);
  std::vector<TrajectoryRow> rows;
  std::vector<ControllerRecord> controller;
  for (Slot k = 0; k < slots; ++k) {
    rows.push_back(rowAt(parts, k, controller.empty() ? nullptr : &controller.back()));
    controller.push_back(rows.back().controller);
    outputs.append(rows.back());
    recorder.add(rows.back());
  }
  recorder.finish();
  RunMetrics metrics = computeMetrics(rows, config);
  // Each part's gaps, once: for the dds: section, the verdict and the warnings.
  std::vector<PartAbsence> absences;
  parts.forEach([&](const char* name, const auto& history) { absences.push_back({name, history.gaps(parts.seen())}); });
  const RealtimeVerdict verdict = judgeRealtime(stats, config.run.max_deadline_miss_fraction, absences);
  if (realtime) {
    for (auto [link, producer] : {std::pair{&metrics.sensor_to_controller, Duty::kSensor},
                                  std::pair{&metrics.controller_to_actuator, Duty::kController}}) {
      const LinkNetwork network = linkNetwork(stats, producer);
      link->network_dropped = network.dropped;
      link->network_late_slots = network.late;
    }
    if (verdict.degraded) spdlog::warn("degraded real-time run: {}", verdict.reason);
  }
  outputs.writeMetrics(metricsYaml(metrics, config) +
                       ddsSection(stats, run_id, complete, static_cast<std::size_t>(slots), parts, absences) +
                       (realtime ? realtimeSection(stats, controller, verdict) : ""));
  for (const PartAbsence& absence : absences) {
    for (const auto& [first, last] : absence.slots) spdlog::warn("{}: no rows for slots {}..{}", absence.part, first, last);
  }
  if (slots == 0) {
    // metrics.yaml is written all the same: its dds: section tells how the
    // processes ended (e.g. a role contested at start-up).
    std::string why;
    parts.forEach([&](const char* name, const auto& history) {
      if (history.at(0) == nullptr) {
        why += std::string(why.empty() ? "" : ", ") + name + (history.found ? " has no slot 0" : ".csv is missing");
      }
    });
    spdlog::error("merged no slot of run {} in {}: {}", run_id, run_dir, why);
    return kMergeExitNothing;
  }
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
  app.add_option("--run", run_dir, "Folder holding the run's parts; the outputs are written there")
      ->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  if (const std::optional<int> status = ugv::parseCommandLine(app, argc, argv)) return *status;
  spdlog::set_level(spdlog::level::from_str(log_level));
  try {
    return ugv::merge(args, run_dir);
  } catch (const std::exception& e) {
    spdlog::error("merge failed: {}", e.what());
    return 1;
  }
}
