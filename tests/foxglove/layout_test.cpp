// deploy/foxglove/ugv_layout.json names only what the channels hold: every
// topic its panels show is a channel of foxglove/channels.hpp, and every
// field a plot draws is a property of that channel's schema. It has the
// panels the README promises: a 3-D scene, plots of the links, raw messages.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <functional>
#include <string>

#include "foxglove/channels.hpp"

namespace ugv {
namespace {

using nlohmann::json;

const ChannelSpec* channelOf(const std::string& topic) {
  for (const ChannelSpec& spec : foxgloveChannels()) {
    if (spec.topic == topic) return &spec;
  }
  return nullptr;
}

TEST(FoxgloveLayout, NamesOnlyChannelsAndSchemaFields) {
  std::ifstream in(std::string(UGV_SOURCE_DIR) + "/deploy/foxglove/ugv_layout.json");
  ASSERT_TRUE(in) << "deploy/foxglove/ugv_layout.json is missing";
  const json layout = json::parse(in);
  int scenes = 0, plots = 0, raws = 0;
  for (const auto& [panel, config] : layout.at("configById").items()) {
    if (panel.rfind("3D!", 0) == 0) {
      ++scenes;
      for (const auto& [topic, shown] : config.at("topics").items()) EXPECT_NE(channelOf(topic), nullptr) << panel << ": " << topic;
    } else if (panel.rfind("Plot!", 0) == 0) {
      ++plots;
      for (const json& path : config.at("paths")) {
        const std::string value = path.at("value");
        const std::size_t dot = value.find('.');
        ASSERT_NE(dot, std::string::npos) << value;
        const ChannelSpec* spec = channelOf(value.substr(0, dot));
        ASSERT_NE(spec, nullptr) << panel << ": " << value;
        EXPECT_TRUE(json::parse(spec->schema).at("properties").contains(value.substr(dot + 1))) << panel << ": " << value;
      }
    } else if (panel.rfind("RawMessages!", 0) == 0) {
      ++raws;
      EXPECT_NE(channelOf(config.at("topicPath")), nullptr) << panel;
    }
  }
  EXPECT_EQ(scenes, 1);
  EXPECT_GE(plots, 1);
  EXPECT_GE(raws, 1);
  // Every panel of the tree is configured.
  std::function<void(const json&)> walk = [&](const json& node) {
    if (node.is_string()) {
      EXPECT_TRUE(layout["configById"].contains(node.get<std::string>())) << node;
      return;
    }
    walk(node.at("first"));
    walk(node.at("second"));
  };
  walk(layout.at("layout"));
}

}  // namespace
}  // namespace ugv
