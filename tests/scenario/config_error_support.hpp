// What the scenario tests share: the message of the ConfigError a
// configuration raises.
#pragma once

#include <string>
#include <vector>

#include "scenario/config_error.hpp"
#include "scenario/scenario_config.hpp"

namespace ugv::test {

/// The message of the ConfigError loading `files` with `overrides` throws;
/// empty if it loads.
inline std::string configErrorOf(const std::vector<std::string>& files, const std::vector<std::string>& overrides = {}) {
  try {
    loadScenario(files, overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace ugv::test
