// The files a run leaves in its output folder, written as the run goes so
// that a run killed midway keeps every slot it finished:
//   trajectory.csv  one row per slot (see trajectory_row.hpp); deterministic
//   timing.csv      slot, controller compute time in ms (wall clock)
//   obstacles.csv   the obstacles' initial states (constant-velocity motion)
//   predictions.csv slot, node, x, y: the controller's predicted path per slot
//                   (only for writers that call appendPredictions); deterministic
//   metrics.yaml    written at the end (see metrics.hpp)
//   config.yaml     the effective configuration (ScenarioConfig::effective_yaml)
// Owns its open files; movable, not copyable.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "common/atomic_file.hpp"
#include "scenario/scenario_config.hpp"
#include "sim/core/trajectory_row.hpp"

namespace ugv {

class RunOutputs {
 public:
  /// Creates `directory` if needed and opens the per-slot files; throws
  /// std::runtime_error naming the path if it cannot.
  RunOutputs(const std::string& directory, const ScenarioConfig& config);

  /// Appends one slot (trajectory.csv, and its compute time to timing.csv)
  /// and flushes it to the OS.
  void append(const TrajectoryRow& row);
  /// Appends the predicted path decided at `slot` (one line per node; none for
  /// an empty path) to predictions.csv, created on the first call, and flushes.
  void appendPredictions(Slot slot, const std::vector<Pose>& path);
  /// Writes metrics.yaml (atomically: temp file, then rename).
  void writeMetrics(const std::string& yaml) const;

  const std::string& directory() const { return directory_; }

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  using File = std::unique_ptr<std::FILE, FileCloser>;
  File open(const std::string& name) const;

  std::string directory_;
  File trajectory_;
  File timing_;
  File predictions_;
};

}  // namespace ugv
