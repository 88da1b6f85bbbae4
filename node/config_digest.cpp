#include "node/config_digest.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <stdexcept>

#include "common/random_streams.hpp"

namespace ugv {

ConfigDigests configDigests(const std::string& effective_yaml) {
  const YAML::Node root = YAML::Load(effective_yaml);
  if (!root.IsMap()) throw std::invalid_argument("an effective configuration is a YAML map");
  ConfigDigests digests;
  for (const auto& entry : root) {
    YAML::Emitter value;
    value << entry.second;
    digests.push_back({entry.first.as<std::string>(), hashPurpose(value.c_str())});
  }
  return digests;
}

namespace {

const KeyDigest* find(const ConfigDigests& digests, const std::string& key) {
  const auto it = std::find_if(digests.begin(), digests.end(), [&](const KeyDigest& d) { return d.key == key; });
  return it == digests.end() ? nullptr : &*it;
}

}  // namespace

std::vector<std::string> differingKeys(const ConfigDigests& a, const ConfigDigests& b) {
  std::vector<std::string> keys;
  for (const KeyDigest& d : a) {
    const KeyDigest* other = find(b, d.key);
    if (other == nullptr || other->digest != d.digest) keys.push_back(d.key);
  }
  for (const KeyDigest& d : b) {
    if (find(a, d.key) == nullptr) keys.push_back(d.key);
  }
  return keys;
}

}  // namespace ugv
