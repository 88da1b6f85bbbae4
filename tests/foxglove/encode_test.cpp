// The channels' messages: hand-derived stamps, poses and scene entities, the
// values of the records bit for bit, and every message holding each
// property its channel's JSON Schema requires (with the type it names).
#include "foxglove/encode.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <set>
#include <string>

#include "common/angles.hpp"

namespace ugv {
namespace {

using nlohmann::json;

/// Fails naming the path unless `value` has every property `schema`
/// requires, each of the type it names, recursively.
void expectConforms(const json& schema, const json& value, const std::string& where) {
  const json& type = schema.at("type");
  const auto is = [&](const std::string& t) {
    if (t == "null") return value.is_null();
    if (t == "object") return value.is_object();
    if (t == "array") return value.is_array();
    if (t == "string") return value.is_string();
    if (t == "boolean") return value.is_boolean();
    if (t == "integer") return value.is_number_integer();
    return t == "number" && value.is_number();
  };
  bool ok = false;
  for (const json& t : type.is_array() ? type : json::array({type})) ok = ok || is(t.get<std::string>());
  ASSERT_TRUE(ok) << where << ": " << value.dump() << " is not " << type.dump();
  if (value.is_object()) {
    for (const json& key : schema.at("required")) {
      ASSERT_TRUE(value.contains(key.get<std::string>())) << where << " lacks " << key;
      expectConforms(schema.at("properties").at(key.get<std::string>()), value.at(key.get<std::string>()),
                     where + "." + key.get<std::string>());
    }
  }
  if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) expectConforms(schema.at("items"), value[i], where + "[" + std::to_string(i) + "]");
  }
}

void expectAllConform(const std::vector<FoxgloveMessage>& messages) {
  for (const FoxgloveMessage& m : messages) {
    const ChannelSpec& spec = channelSpec(m.channel);
    expectConforms(json::parse(spec.schema), json::parse(m.data), spec.topic);
  }
}

json only(const std::vector<FoxgloveMessage>& messages, FoxgloveChannel channel) {
  json found;
  int count = 0;
  for (const FoxgloveMessage& m : messages) {
    if (m.channel == channel) {
      found = json::parse(m.data);
      ++count;
    }
  }
  EXPECT_EQ(count, 1) << channelSpec(channel).topic;
  return found;
}

TEST(FoxgloveChannels, AreListedInIdOrderWithUniqueTopicsAndTitledSchemas) {
  std::set<std::string> topics;
  for (std::size_t i = 0; i < foxgloveChannels().size(); ++i) {
    const ChannelSpec& spec = foxgloveChannels()[i];
    EXPECT_EQ(static_cast<std::size_t>(spec.id), i);
    EXPECT_TRUE(topics.insert(spec.topic).second) << spec.topic;
    EXPECT_EQ(json::parse(spec.schema).at("title"), spec.schema_name);
  }
  EXPECT_EQ(channelSpec(FoxgloveChannel::kTruePose).schema_name, "foxglove.PoseInFrame");
  EXPECT_EQ(channelSpec(FoxgloveChannel::kScene).schema_name, "foxglove.SceneUpdate");
  EXPECT_EQ(channelSpec(FoxgloveChannel::kTransforms).schema_name, "foxglove.FrameTransform");
}

TEST(SlotTime, IsTheSlotTimesTheRoundedSlotLength) {
  EXPECT_EQ(slotTimeNs(0, 0.01), 0);
  EXPECT_EQ(slotTimeNs(250, 0.01), 2'500'000'000);
  EXPECT_EQ(slotTimeNs(4999, 0.01), 49'990'000'000);
  EXPECT_EQ(slotTimeNs(3, 0.02), 60'000'000);
}

TEST(EncodePlant, StampsTheSlotAndCarriesTruthAndObstaclesExactly) {
  PlantTelemetry plant;
  plant.record.slot = 250;
  plant.record.time_s = 2.5;
  plant.record.truth = Pose{0.1 + 0.2, -1.0 / 3.0, kPi / 2.0};  // values with long expansions
  plant.record.reference = Pose{3.0, 4.0, 0.0};
  plant.record.applied = Input{0.7, -0.25};
  plant.obstacles = {Obstacle{7, 1.5, -2.0, 0.0, 0.3, 0.25}, Obstacle{9, 0.0, 0.0, 1.0, 0.0, 0.5}};
  plant.deadline_misses = 0;
  std::vector<FoxgloveMessage> out;
  encodeTelemetry(plant, 0.01, out);
  expectAllConform(out);
  for (const FoxgloveMessage& m : out) EXPECT_EQ(m.log_time_ns, 2'500'000'000);

  const json pose = only(out, FoxgloveChannel::kTruePose);
  EXPECT_EQ(pose["timestamp"]["sec"], 2);
  EXPECT_EQ(pose["timestamp"]["nsec"], 500'000'000);
  EXPECT_EQ(pose["frame_id"], "world");
  EXPECT_EQ(pose["pose"]["position"]["x"].get<double>(), 0.1 + 0.2);  // bit for bit
  EXPECT_EQ(pose["pose"]["position"]["y"].get<double>(), -1.0 / 3.0);
  EXPECT_DOUBLE_EQ(pose["pose"]["orientation"]["z"].get<double>(), std::sqrt(0.5));  // yaw pi/2
  EXPECT_DOUBLE_EQ(pose["pose"]["orientation"]["w"].get<double>(), std::sqrt(0.5));

  const json tf = only(out, FoxgloveChannel::kTransforms);
  EXPECT_EQ(tf["parent_frame_id"], "world");
  EXPECT_EQ(tf["child_frame_id"], "ugv");

  const json scene = only(out, FoxgloveChannel::kScene);
  ASSERT_EQ(scene["entities"].size(), 4u);  // two obstacles, the reference, the vehicle
  EXPECT_EQ(scene["entities"][0]["id"], "obstacle/7");
  const json& cylinder = scene["entities"][0]["cylinders"][0];
  EXPECT_EQ(cylinder["pose"]["position"]["x"], 1.5);
  EXPECT_EQ(cylinder["pose"]["position"]["y"], -2.0);
  EXPECT_EQ(cylinder["size"]["x"], 0.5);  // the diameter
  EXPECT_EQ(scene["entities"][1]["id"], "obstacle/9");
  EXPECT_EQ(scene["entities"][2]["spheres"][0]["pose"]["position"]["x"], 3.0);

  const json status = only(out, FoxgloveChannel::kPlant);
  EXPECT_EQ(status["slot"], 250);
  EXPECT_EQ(status["v"], 0.7);
  EXPECT_EQ(status["omega"], -0.25);
  EXPECT_DOUBLE_EQ(status["position_error_m"].get<double>(), std::hypot(3.0 - 0.3, 4.0 + 1.0 / 3.0));
  EXPECT_EQ(status["deadline_misses"], 0);
}

TEST(EncodeController, GrowsEachKeptDiscByTheSafetyRadiusAndReportsTheCovariance) {
  ControllerTelemetry c;
  c.record.slot = 3;
  c.record.estimate = Pose{1.0, 2.0, 0.5};
  c.record.sensor_age = 2;
  c.record.compute_ms = 0.75;
  c.covariance = std::array<double, 9>{0.04, 0.001, 0.0, 0.001, 0.09, 0.0, 0.0, 0.0, 0.0001};
  c.planned = {Pose{1.0, 2.0, 0.5}, Pose{1.1, 2.05, 0.5}, Pose{1.2, 2.1, 0.5}};
  c.kept_clear = {Obstacle{4, 5.0, 6.0, 0.0, 0.0, 0.3}};
  c.safety_radius = 0.54;
  std::vector<FoxgloveMessage> out;
  encodeTelemetry(c, 0.01, out);
  expectAllConform(out);

  const json scene = only(out, FoxgloveChannel::kScene);
  ASSERT_EQ(scene["entities"][0]["id"], "safety_discs");
  EXPECT_DOUBLE_EQ(scene["entities"][0]["cylinders"][0]["size"]["x"].get<double>(), 2.0 * (0.3 + 0.54));
  ASSERT_EQ(scene["entities"][2]["id"], "planned_nodes");
  EXPECT_EQ(scene["entities"][2]["lines"][0]["points"].size(), 3u);
  EXPECT_EQ(scene["entities"][2]["lines"][0]["points"][2]["x"], 1.2);
  ASSERT_EQ(scene["entities"][3]["id"], "path_window");
  EXPECT_TRUE(scene["entities"][3]["lines"][0]["points"].empty());  // none in force: the old one is cleared

  const json status = only(out, FoxgloveChannel::kController);
  EXPECT_DOUBLE_EQ(status["std_x_m"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(status["std_y_m"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(status["std_theta_rad"].get<double>(), 0.01);
  EXPECT_EQ(status["aoi_s2c_slots"], 2);
  EXPECT_EQ(status["solve_ms"], 0.75);
  EXPECT_EQ(status["planned_nodes"], 3);
  EXPECT_TRUE(status["deadline_misses"].is_null());  // unknown, not zero
  EXPECT_EQ(only(out, FoxgloveChannel::kTransforms)["child_frame_id"], "ugv_estimate");
}

TEST(EncodeController, WithoutACovarianceSaysSo) {
  ControllerTelemetry c;
  std::vector<FoxgloveMessage> out;
  encodeTelemetry(c, 0.01, out);
  expectAllConform(out);
  const json status = only(out, FoxgloveChannel::kController);
  EXPECT_TRUE(status["covariance"].is_null());
  EXPECT_TRUE(status["std_x_m"].is_null());
  EXPECT_TRUE(status["aoi_s2c_slots"].is_null());
}

TEST(EncodeLink, ALostPacketHasNoDelayAndADeliveredOneItsDelayInMs) {
  LinkTelemetry link{true, LinkRecord{12, false, 3, 1, false}, 2L};
  std::vector<FoxgloveMessage> out;
  encodeTelemetry(link, 0.01, out);
  link = LinkTelemetry{false, LinkRecord{12, true, 0, 0, false}, std::nullopt};
  encodeTelemetry(link, 0.01, out);
  expectAllConform(out);
  const json s2c = only(out, FoxgloveChannel::kS2cLink);
  EXPECT_EQ(s2c["lost"], false);
  EXPECT_EQ(s2c["delay_slots"], 3);
  EXPECT_DOUBLE_EQ(s2c["delay_ms"].get<double>(), 30.0);
  EXPECT_EQ(s2c["deadline_misses"], 2);
  const json c2a = only(out, FoxgloveChannel::kC2aLink);
  EXPECT_EQ(c2a["lost"], true);
  EXPECT_TRUE(c2a["delay_ms"].is_null());
  EXPECT_EQ(out[1].log_time_ns, 120'000'000);
}

TEST(EncodeActuator, CarriesTheAppliedInputAndItsAge) {
  ActuatorTelemetry a{ActuatorRecord{5, Input{0.5, 0.1}, 4, false, 1}, 0L};
  std::vector<FoxgloveMessage> out;
  encodeTelemetry(a, 0.01, out);
  expectAllConform(out);
  const json status = only(out, FoxgloveChannel::kActuator);
  EXPECT_EQ(status["v"], 0.5);
  EXPECT_EQ(status["aoi_c2a_slots"], 4);
  EXPECT_EQ(status["sequences_delivered"], 1);
}

}  // namespace
}  // namespace ugv
