#include "sim/core/run_outputs.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <stdexcept>

namespace ugv {

RunOutputs::File RunOutputs::open(const std::string& name) const {
  const std::string path = (std::filesystem::path(directory_) / name).string();
  File file(std::fopen(path.c_str(), "w"));
  if (!file) throw std::runtime_error("cannot open " + path + " for writing");
  return file;
}

RunOutputs::RunOutputs(const std::string& directory, const ScenarioConfig& config) : directory_(directory) {
  std::error_code error;
  std::filesystem::create_directories(directory_, error);
  if (error) throw std::runtime_error("cannot create output folder " + directory_ + ": " + error.message());
  trajectory_ = open("trajectory.csv");
  timing_ = open("timing.csv");
  std::fprintf(trajectory_.get(), "%s\n", trajectoryCsvHeader().c_str());
  std::fprintf(timing_.get(), "slot,compute_ms,guide_ms,guide_wait_ms\n");

  std::string obstacles = "id,x,y,heading,speed,radius\n";
  for (const Obstacle& o : config.obstacles) {
    obstacles += fmt::format("{},{},{},{},{},{}\n", o.id, o.x, o.y, o.heading, o.speed, o.radius);
  }
  writeFileAtomically((std::filesystem::path(directory_) / "obstacles.csv").string(), obstacles);
  writeEffectiveConfig(directory_, config);
}

void RunOutputs::append(const TrajectoryRow& row) {
  std::fprintf(trajectory_.get(), "%s\n", toCsvLine(row).c_str());
  std::fprintf(timing_.get(), "%lld,%s\n", static_cast<long long>(row.slot()),
               fmt::format("{:.4f},{:.4f},{:.4f}", row.controller.compute_ms, row.controller.guide_ms,
                           row.controller.guide_wait_ms).c_str());
  std::fflush(trajectory_.get());
  std::fflush(timing_.get());
}

void RunOutputs::appendPredictions(Slot slot, const std::vector<Pose>& path) {
  if (!predictions_) {
    predictions_ = open("predictions.csv");
    std::fprintf(predictions_.get(), "slot,node,x,y\n");
  }
  std::string lines;
  for (std::size_t node = 0; node < path.size(); ++node) {
    lines += fmt::format("{},{},{},{}\n", slot, node, path[node].x, path[node].y);
  }
  std::fputs(lines.c_str(), predictions_.get());
  std::fflush(predictions_.get());
}

void RunOutputs::writeMetrics(const std::string& yaml) const {
  writeFileAtomically((std::filesystem::path(directory_) / "metrics.yaml").string(), yaml);
}

}  // namespace ugv
