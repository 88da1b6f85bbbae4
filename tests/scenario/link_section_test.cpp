// The channel.<link> keys of the models beyond the paper: read, defaulted,
// validated, and a trace file resolved against the file that named it.
#include "scenario/link_section.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/scenario/config_error_support.hpp"
#include "scenario/scenario_config.hpp"

namespace ugv {
namespace {

const std::filesystem::path kDir = std::filesystem::path(UGV_BINARY_DIR) / "link_section_test";

std::string write(const std::string& name, const std::string& text) {
  std::filesystem::create_directories((kDir / name).parent_path());
  std::ofstream(kDir / name) << text;
  return (kDir / name).string();
}

std::string errorOf(const std::string& file, const std::vector<std::string>& overrides = {}) {
  return test::configErrorOf({file}, overrides);
}

TEST(LinkSection, DefaultsArePaperIndependentBlocks) {
  const ScenarioConfig c = loadScenario(write("empty.yaml", "duration_s: 1\n"));
  EXPECT_EQ(c.sensor_to_controller.loss_model, LossModel::kPaper);
  EXPECT_EQ(c.sensor_to_controller.fading_doppler_hz, 0.0);
  EXPECT_EQ(c.sensor_to_controller.block_period_s, 0.01);
}

TEST(LinkSection, ReadsTheChainAndTheDoppler) {
  const ScenarioConfig c = loadScenario(
      write("ge.yaml", "channel:\n  controller_to_actuator:\n    loss_model: gilbert_elliott\n"
                       "    gilbert_elliott: {p_good_to_bad: 0.1, p_bad_to_good: 0.2, loss_good: 0.05, loss_bad: 0.7}\n"
                       "    fading: {doppler_hz: 12.5}\n"));
  const LinkOptions& l = c.controller_to_actuator;
  EXPECT_EQ(l.loss_model, LossModel::kGilbertElliott);
  EXPECT_EQ(l.gilbert_elliott.p_good_to_bad, 0.1);
  EXPECT_EQ(l.gilbert_elliott.p_bad_to_good, 0.2);
  EXPECT_EQ(l.gilbert_elliott.loss_good, 0.05);
  EXPECT_EQ(l.gilbert_elliott.loss_bad, 0.7);
  EXPECT_EQ(l.fading_doppler_hz, 12.5);
}

TEST(LinkSection, ResolvesTheTraceAgainstItsFileAndWidensTauMax) {
  write("traces/t.csv", "dropped,delay_slots\n0,7\n1,0\n0,2\n");
  const std::string file = write("with_trace.yaml",
                                 "channel: {sensor_to_controller: {loss_model: trace, trace_file: traces/t.csv}}\n");
  const ScenarioConfig c = loadScenario(file);
  ASSERT_EQ(c.sensor_to_controller.trace.size(), 3u);
  EXPECT_EQ(c.sensor_to_controller.trace[0].delay_slots, 7);
  EXPECT_EQ(c.sensor_to_controller.max_delay_slots, 7);  // the trace's longest delay
  EXPECT_NE(c.effective_yaml.find("trace_file: " + (kDir / "traces/t.csv").string()), std::string::npos)
      << c.effective_yaml;
}

TEST(LinkSection, BadValuesAndBadTracesAreNamed) {
  const std::string base = write("base.yaml", "duration_s: 1\n");
  EXPECT_NE(errorOf(base, {"channel.sensor_to_controller.gilbert_elliott.loss_bad=1.5"})
                .find("channel.sensor_to_controller.gilbert_elliott.loss_bad"),
            std::string::npos);
  EXPECT_NE(errorOf(base, {"channel.sensor_to_controller.gilbert_elliott={p_good_to_bad: 0, p_bad_to_good: 0}"})
                .find("can change state"),
            std::string::npos);
  EXPECT_NE(errorOf(base, {"channel.sensor_to_controller.fading.doppler_hz=-1"}).find("doppler_hz"),
            std::string::npos);
  EXPECT_NE(errorOf(base, {"channel.sensor_to_controller.fading.doppler=1"}).find("unknown key"), std::string::npos);
  EXPECT_NE(errorOf(base, {"channel.sensor_to_controller.loss_model=trace"}).find("is required with loss_model trace"),
            std::string::npos);
  EXPECT_NE(errorOf(base, {"channel.sensor_to_controller.trace_file=x.csv"}).find("only read with loss_model trace"),
            std::string::npos);
  const std::string bad = write("traces/bad.csv", "dropped,delay_slots\n0,1\n0,x\n");
  const std::string message =
      errorOf(base, {"channel.sensor_to_controller.loss_model=trace", "channel.sensor_to_controller.trace_file=" + bad});
  EXPECT_EQ(message.rfind(bad, 0), 0u) << message;  // names the trace file first
  EXPECT_NE(message.find("line 3: expected delay_slots"), std::string::npos) << message;
  const std::string missing = errorOf(
      base, {"channel.sensor_to_controller.loss_model=trace", "channel.sensor_to_controller.trace_file=/nonexistent.csv"});
  EXPECT_NE(missing.find("/nonexistent.csv"), std::string::npos) << missing;
  EXPECT_NE(missing.find("cannot open"), std::string::npos) << missing;
}

}  // namespace
}  // namespace ugv
