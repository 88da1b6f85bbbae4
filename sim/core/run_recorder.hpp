// run.mcap of a run folder, from its rows: what ugv_sim and ugv_merge record
// for Foxglove (foxglove/run_recording.hpp), unless foxglove.mcap is off.
// The obstacles are the scenario's, moved to each slot as the plant moves
// them; the controller's covariance, planned nodes, kept-clear discs and
// path window are there when the row's decision is given (ugv_sim), and
// absent from a merged run, whose parts do not hold them.
#pragma once

#include <optional>
#include <string>

#include "controller/controller_station.hpp"
#include "foxglove/run_recording.hpp"
#include "scenario/scenario_config.hpp"
#include "sensor/obstacle_field.hpp"
#include "sim/core/trajectory_row.hpp"

namespace ugv {

class RunRecorder {
 public:
  /// Opens <directory>/run.mcap if config.foxglove.mcap; otherwise records nothing.
  RunRecorder(const std::string& directory, const ScenarioConfig& config);

  /// Records one slot; `decision`, if known, is the controller's of that slot.
  void add(const TrajectoryRow& row, const ControlDecision* decision = nullptr);
  /// Completes the file (summary, index); logs its size.
  void finish();

 private:
  std::optional<RunRecording> recording_;
  ObstacleField obstacles_;
  double safety_radius_;
  /// Lock-step has no deadline: 0 misses. A merged real-time run's are not
  /// known slot by slot.
  std::optional<long> deadline_misses_;
};

}  // namespace ugv
