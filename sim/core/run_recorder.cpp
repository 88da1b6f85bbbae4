#include "sim/core/run_recorder.hpp"

#include <spdlog/spdlog.h>

namespace ugv {

RunRecorder::RunRecorder(const std::string& directory, const ScenarioConfig& config)
    : obstacles_(config.obstacles, config.ts_s), safety_radius_(config.robot.safety_radius_m) {
  if (config.foxglove.mcap) recording_.emplace(directory, config.ts_s);
  if (config.run.mode == RunMode::kLockstep) deadline_misses_ = 0;
}

void RunRecorder::add(const TrajectoryRow& row, const ControlDecision* decision) {
  if (!recording_) return;
  recording_->add(PlantTelemetry{row.sensor, obstacles_.at(row.slot()), deadline_misses_});
  ControllerTelemetry controller = decision != nullptr
                                       ? controllerTelemetry(row.controller, *decision, safety_radius_)
                                       : ControllerTelemetry{row.controller, std::nullopt, {}, {}, safety_radius_, {}, {}};
  controller.deadline_misses = deadline_misses_;
  recording_->add(controller);
  recording_->add(LinkTelemetry{true, row.s2c, deadline_misses_});
  recording_->add(LinkTelemetry{false, row.c2a, deadline_misses_});
  recording_->add(ActuatorTelemetry{row.actuator, deadline_misses_});
}

void RunRecorder::finish() {
  if (!recording_) return;
  recording_->finish();
  spdlog::info("{}: {} messages, {:.1f} MB", RunRecording::kFile, recording_->messageCount(),
               static_cast<double>(recording_->bytesWritten()) / 1e6);
}

}  // namespace ugv
