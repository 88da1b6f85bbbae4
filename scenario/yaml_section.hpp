// A validating view of one YAML mapping.
//
// Each accessor reads one key, checks its type and range, and remembers that
// the key is known; finish() then rejects any key that nobody asked for, so a
// misspelt key is an error instead of a silently ignored setting. Every
// failure throws ConfigError naming the file, the full dotted key and what was
// expected.
//
// Value type holding YAML::Node handles (which share the document): cheap to
// copy; copies share the set of consumed keys.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "scenario/config_error.hpp"

namespace ugv {

/// Closed interval [min, max] with an optional open lower end.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;

  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  static Range nonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false}; }
  static Range between(double lo, double hi) { return {lo, hi, false}; }
  std::string describe() const;
  bool contains(double v) const;
};

class YamlSection {
 public:
  /// `node` may be undefined/null: then every key takes its default.
  YamlSection(YAML::Node node, std::string file, std::string path);

  double number(const std::string& key, double fallback, Range range = {}) const;
  double requiredNumber(const std::string& key, Range range = {}) const;
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t min,
                       std::int64_t max) const;
  bool boolean(const std::string& key, bool fallback) const;
  /// Any non-empty scalar string.
  std::string text(const std::string& key, const std::string& fallback) const;
  /// One of `choices`; the error lists them.
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& choices) const;
  /// A fixed-length list of numbers, each in `range`.
  std::vector<double> numbers(const std::string& key, const std::vector<double>& fallback,
                              Range range = {}) const;

  /// An integer or a non-empty list of integers, each in [min, max]; empty
  /// optional when the key is absent. A scalar comes back as a list of one.
  std::optional<std::vector<std::int64_t>> integerOrList(const std::string& key, std::int64_t min,
                                                         std::int64_t max) const;

  /// A nested mapping (absent -> empty section using defaults).
  YamlSection section(const std::string& key) const;
  /// A list of mappings (absent -> empty).
  std::vector<YamlSection> list(const std::string& key) const;

  bool has(const std::string& key) const;
  /// Throws on any key not read through this section.
  void finish() const;

  /// Builds a ConfigError for `key` of this section.
  ConfigError error(const std::string& key, const std::string& expectation) const;
  std::string keyPath(const std::string& key) const;

 private:
  YAML::Node child(const std::string& key) const;
  double toNumber(const YAML::Node& node, const std::string& key_path) const;
  std::int64_t toInteger(const YAML::Node& node, const std::string& key, std::int64_t min, std::int64_t max,
                         const std::string& expected) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> consumed_;
};

/// Loads a YAML file; a missing or unparsable file is a ConfigError.
YAML::Node loadYamlFile(const std::string& file);

/// Applies `key.path=value` to the document (value parsed as YAML, so
/// "[1, 2]" is a list and "abc" a string). Throws ConfigError if the
/// assignment is malformed or walks through a non-mapping.
void applyOverride(YAML::Node& root, const std::string& assignment, const std::string& file);

}  // namespace ugv
