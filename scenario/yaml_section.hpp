// A validating view of one YAML mapping.
//
// Each accessor reads one key, checks its type and range, and remembers that
// the key is known; finish() then rejects any key that nobody asked for, so a
// misspelt key is an error instead of a silently ignored setting. Every
// failure throws ConfigError naming the file that set the key (a document
// may be merged from several layers, see loadLayers()), the full dotted key
// and what was expected.
//
// Every accessor also records the value it returns, default or not, in the
// `expanded` document: after a whole scenario is read that document is the
// fully expanded effective configuration, and reading it again gives the
// same values bit for bit (numbers are written in the shortest form that
// parses back to the same double).
//
// Value type holding YAML::Node handles (which share the document): cheap to
// copy; copies share the set of consumed keys.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <limits>
#include <map>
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

/// Where a key of a merged document came from.
struct ConfigOrigin {
  std::string label;   ///< for messages: the file, or "--set key=value"
  std::string folder;  ///< relative paths in its values are resolved here ("" = working directory)
};

/// The origin of every key of a merged document: the layer that last set it.
class ConfigOrigins {
 public:
  explicit ConfigOrigins(ConfigOrigin fallback) : fallback_(std::move(fallback)) {}
  /// `path` (dotted) and everything below it now come from `origin`.
  void set(const std::string& path, const ConfigOrigin& origin);
  /// The origin of the longest recorded prefix of `path`, else the fallback.
  const ConfigOrigin& of(const std::string& path) const;

 private:
  ConfigOrigin fallback_;
  std::map<std::string, ConfigOrigin> by_path_;
};

class YamlSection {
 public:
  /// One document read from `file`. `node` may be undefined/null: then every
  /// key takes its default.
  YamlSection(YAML::Node node, std::string file, std::string path);
  /// The top level of a merged document; its values are recorded in
  /// `expanded` (a mapping).
  YamlSection(YAML::Node node, std::shared_ptr<const ConfigOrigins> origins, YAML::Node expanded);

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
  /// Where `key` was set (for relative paths in its value).
  const ConfigOrigin& originOf(const std::string& key) const;
  /// Replaces the recorded value of `key` (e.g. by a path made absolute).
  void record(const std::string& key, const std::string& scalar) const;

 private:
  YamlSection(YAML::Node node, std::shared_ptr<const ConfigOrigins> origins, std::string path, YAML::Node expanded);
  YAML::Node child(const std::string& key) const;
  double toNumber(const YAML::Node& node, const std::string& key_path) const;
  std::int64_t toInteger(const YAML::Node& node, const std::string& key, std::int64_t min, std::int64_t max,
                         const std::string& expected) const;
  ConfigError errorAt(const std::string& key_path, const std::string& expectation) const;

  YAML::Node node_;
  std::shared_ptr<const ConfigOrigins> origins_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> consumed_;
  mutable YAML::Node expanded_;  ///< this section's mapping in the expanded document
};

/// A number in the shortest text that parses back to the same double.
std::string exactNumberText(double value);

/// Loads a YAML file; a missing or unparsable file is a ConfigError.
YAML::Node loadYamlFile(const std::string& file);

/// A document merged from layers, and where each of its keys came from.
struct LayeredDocument {
  YAML::Node root;
  std::shared_ptr<ConfigOrigins> origins;
};

/// Loads `files` in order (at least one), each a mapping, and merges them:
/// a later file overrides an earlier one key by key; mappings merge deeply,
/// anything else (scalars, lists) is replaced whole. Then applies each
/// `--set` assignment (applyOverride). Throws ConfigError.
LayeredDocument loadLayers(const std::vector<std::string>& files, const std::vector<std::string>& overrides);

/// Applies `key.path=value` to the document (value parsed as YAML, so
/// "[1, 2]" is a list and "abc" a string). Throws ConfigError if the
/// assignment is malformed or walks through a non-mapping.
void applyOverride(LayeredDocument& document, const std::string& assignment);

}  // namespace ugv
