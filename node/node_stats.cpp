#include "node/node_stats.hpp"

#include "node/incarnation.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <stdexcept>

namespace ugv {

std::string statsFileName(const std::string& role) { return role + ".stats.yaml"; }

std::string processName(const NodeStats& stats) {
  return stats.incarnation == 1 ? stats.role : stats.role + "." + std::to_string(stats.incarnation);
}

void writeNodeStats(const std::string& directory, const NodeStats& stats) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "role" << YAML::Value << stats.role;
  out << YAML::Key << "run_id" << YAML::Value << YAML::DoubleQuoted << stats.run_id;
  out << YAML::Key << "incarnation" << YAML::Value << stats.incarnation;
  out << YAML::Key << "first_slot" << YAML::Value << stats.first_slot;
  out << YAML::Key << "exit_code" << YAML::Value << stats.exit_code;
  out << YAML::Key << "outcome" << YAML::Value << YAML::DoubleQuoted << stats.outcome;
  out << YAML::Key << "slots" << YAML::Value << stats.slots;
  out << YAML::Key << "secure" << YAML::Value << stats.secure;
  out << YAML::Key << "role_contested" << YAML::Value << stats.role_contested;
  out << YAML::Key << "rejected" << YAML::Value << YAML::BeginMap;
  for (const auto& [topic, reasons] : stats.rejected) {
    out << YAML::Key << topic << YAML::Value << YAML::BeginMap;
    for (const auto& [reason, count] : reasons) out << YAML::Key << reason << YAML::Value << count;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "counters" << YAML::Value << YAML::BeginMap;
  for (const auto& [name, count] : stats.counters) out << YAML::Key << name << YAML::Value << count;
  out << YAML::EndMap;
  if (!stats.figures.empty()) {
    out << YAML::Key << "realtime" << YAML::Value << YAML::BeginMap;
    for (const auto& [name, value] : stats.figures) out << YAML::Key << name << YAML::Value << value;
    out << YAML::EndMap;
    out << YAML::Key << "epoch_ns" << YAML::Value << stats.epoch_ns;
    out << YAML::Key << "missed_slots" << YAML::Value << YAML::Flow << stats.missed_slots;
  }
  out << YAML::EndMap;
  const std::string path = directory + "/" + incarnationFile(statsFileName(stats.role), stats.incarnation);
  std::ofstream file(path);
  file << out.c_str() << "\n";
  if (!file.flush()) throw std::runtime_error("cannot write " + path);
}

NodeStats readNodeStats(const std::string& path) {
  try {
    const YAML::Node root = YAML::LoadFile(path);
    NodeStats stats;
    stats.role = root["role"].as<std::string>();
    stats.run_id = root["run_id"].as<std::string>();
    stats.incarnation = root["incarnation"].as<int>(1);
    stats.first_slot = root["first_slot"].as<long>(0);
    stats.exit_code = root["exit_code"].as<int>();
    stats.outcome = root["outcome"].as<std::string>();
    stats.slots = root["slots"].as<long>();
    stats.secure = root["secure"].as<bool>();
    stats.role_contested = root["role_contested"].as<bool>();
    for (const auto& topic : root["rejected"]) {
      for (const auto& reason : topic.second) {
        stats.rejected[topic.first.as<std::string>()][reason.first.as<std::string>()] = reason.second.as<long>();
      }
    }
    for (const auto& counter : root["counters"]) {
      stats.counters[counter.first.as<std::string>()] = counter.second.as<long>();
    }
    if (const YAML::Node figures = root["realtime"]) {
      for (const auto& figure : figures) stats.figures[figure.first.as<std::string>()] = figure.second.as<double>();
      stats.epoch_ns = root["epoch_ns"].as<std::int64_t>();
      stats.missed_slots = root["missed_slots"].as<std::vector<Slot>>();
    }
    return stats;
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": malformed stats file (" + e.what() + ")");
  }
}

long totalRejected(const NodeStats& stats) {
  long total = 0;
  for (const auto& [topic, reasons] : stats.rejected) {
    for (const auto& [reason, count] : reasons) total += count;
  }
  return total;
}

}  // namespace ugv
