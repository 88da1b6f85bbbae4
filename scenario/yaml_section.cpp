#include "scenario/yaml_section.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace ugv {

namespace {

std::string describeNode(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  return "a mapping";
}

std::string formatNumber(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

std::string Range::describe() const {
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (has_min && has_max) return "a number in [" + formatNumber(min) + ", " + formatNumber(max) + "]";
  if (has_min) return std::string("a number ") + (min_exclusive ? "> " : ">= ") + formatNumber(min);
  if (has_max) return "a number <= " + formatNumber(max);
  return "a finite number";
}

bool Range::contains(double v) const {
  if (min_exclusive ? !(v > min) : !(v >= min)) return false;
  return v <= max;
}

namespace {

// A missing key yields an invalid "zombie" node on which most calls (even
// assignment) throw; replace it by a null node, which means "all defaults".
YAML::Node definedOrNull(const YAML::Node& node) {
  return node.IsDefined() ? node : YAML::Node(YAML::NodeType::Null);
}

}  // namespace

std::string exactNumberText(double value) {
  char text[64];
  const auto result = std::to_chars(text, text + sizeof text, value);
  return std::string(text, result.ptr);
}

void ConfigOrigins::set(const std::string& path, const ConfigOrigin& origin) {
  for (auto it = by_path_.lower_bound(path); it != by_path_.end() && it->first.compare(0, path.size(), path) == 0;) {
    const char next = it->first.size() > path.size() ? it->first[path.size()] : '\0';
    it = next == '\0' || next == '.' || next == '[' ? by_path_.erase(it) : std::next(it);
  }
  by_path_[path] = origin;
}

const ConfigOrigin& ConfigOrigins::of(const std::string& path) const {
  for (std::string prefix = path; !prefix.empty();) {
    const auto it = by_path_.find(prefix);
    if (it != by_path_.end()) return it->second;
    const auto cut = prefix.find_last_of(".[");
    prefix = cut == std::string::npos ? std::string() : prefix.substr(0, cut);
  }
  return fallback_;
}

YamlSection::YamlSection(YAML::Node node, std::string file, std::string path)
    : YamlSection(node, std::make_shared<const ConfigOrigins>(ConfigOrigin{std::move(file), ""}), std::move(path),
                  YAML::Node(YAML::NodeType::Map)) {}

YamlSection::YamlSection(YAML::Node node, std::shared_ptr<const ConfigOrigins> origins, YAML::Node expanded)
    : YamlSection(node, std::move(origins), "", expanded) {}

YamlSection::YamlSection(YAML::Node node, std::shared_ptr<const ConfigOrigins> origins, std::string path,
                         YAML::Node expanded)
    : node_(definedOrNull(node)), origins_(std::move(origins)), path_(std::move(path)),
      consumed_(std::make_shared<std::set<std::string>>()), expanded_(expanded) {
  if (!node_.IsNull() && !node_.IsMap()) {
    throw ConfigError(origins_->of(path_).label, path_, "expected a mapping, got " + describeNode(node_));
  }
}

ConfigError YamlSection::errorAt(const std::string& key_path, const std::string& expectation) const {
  return ConfigError(origins_->of(key_path).label, key_path, expectation);
}

const ConfigOrigin& YamlSection::originOf(const std::string& key) const { return origins_->of(keyPath(key)); }

void YamlSection::record(const std::string& key, const std::string& scalar) const { expanded_[key] = scalar; }

std::string YamlSection::keyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

ConfigError YamlSection::error(const std::string& key, const std::string& expectation) const {
  return errorAt(keyPath(key), expectation);
}

YAML::Node YamlSection::child(const std::string& key) const {
  consumed_->insert(key);
  if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& const_node = node_;  // const access never inserts the key
  return const_node[key];
}

bool YamlSection::has(const std::string& key) const {
  if (!node_.IsMap()) return false;
  const YAML::Node& const_node = node_;
  const YAML::Node value = const_node[key];
  return value.IsDefined() && !value.IsNull();
}

double YamlSection::toNumber(const YAML::Node& node, const std::string& key_path) const {
  double value = 0.0;
  bool ok = node.IsScalar();
  if (ok) {
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok || !std::isfinite(value)) {
    throw errorAt(key_path, "expected a finite number, got " + describeNode(node));
  }
  return value;
}

double YamlSection::number(const std::string& key, double fallback, Range range) const {
  if (!has(key)) {
    child(key);
    record(key, exactNumberText(fallback));
    return fallback;
  }
  return requiredNumber(key, range);
}

double YamlSection::requiredNumber(const std::string& key, Range range) const {
  const YAML::Node value = child(key);
  if (!value.IsDefined() || value.IsNull()) throw error(key, "is required: expected " + range.describe());
  const double v = toNumber(value, keyPath(key));
  if (!range.contains(v)) {
    throw error(key, "expected " + range.describe() + ", got " + formatNumber(v));
  }
  record(key, exactNumberText(v));
  return v;
}

std::int64_t YamlSection::toInteger(const YAML::Node& node, const std::string& key, std::int64_t min,
                                    std::int64_t max, const std::string& expected) const {
  long long v = 0;
  try {
    if (!node.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    v = node.as<long long>();
  } catch (const YAML::Exception&) {
    throw error(key, expected + ", got " + describeNode(node));
  }
  if (v < min || v > max) throw error(key, expected + ", got " + std::to_string(v));
  return v;
}

std::int64_t YamlSection::integer(const std::string& key, std::int64_t fallback, std::int64_t min,
                                  std::int64_t max) const {
  const YAML::Node value = child(key);
  const std::int64_t v = !value.IsDefined() || value.IsNull()
                             ? fallback
                             : toInteger(value, key, min, max,
                                         "expected an integer in [" + std::to_string(min) + ", " +
                                             std::to_string(max) + "]");
  record(key, std::to_string(v));
  return v;
}

std::optional<std::vector<std::int64_t>> YamlSection::integerOrList(const std::string& key,
                                                                   std::int64_t min,
                                                                   std::int64_t max) const {
  const YAML::Node value = child(key);
  if (!value.IsDefined() || value.IsNull()) return std::nullopt;
  const std::string expected = "expected an integer or a non-empty list of integers, each in [" +
                               std::to_string(min) + ", " + std::to_string(max) + "]";
  std::vector<YAML::Node> items;
  if (value.IsScalar()) items.push_back(value);
  if (value.IsSequence()) {
    for (std::size_t i = 0; i < value.size(); ++i) items.push_back(value[i]);
  }
  if (items.empty()) throw error(key, expected + ", got " + describeNode(value));
  std::vector<std::int64_t> out;
  YAML::Node recorded(YAML::NodeType::Sequence);
  recorded.SetStyle(YAML::EmitterStyle::Flow);
  for (const YAML::Node& item : items) {
    out.push_back(toInteger(item, key, min, max, expected));
    recorded.push_back(std::to_string(out.back()));
  }
  expanded_[key] = value.IsScalar() ? YAML::Node(std::to_string(out[0])) : recorded;
  return out;
}

bool YamlSection::boolean(const std::string& key, bool fallback) const {
  const YAML::Node value = child(key);
  bool v = fallback;
  if (value.IsDefined() && !value.IsNull()) {
    try {
      if (!value.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
      v = value.as<bool>();
    } catch (const YAML::Exception&) {
      throw error(key, "expected true or false, got " + describeNode(value));
    }
  }
  record(key, v ? "true" : "false");
  return v;
}

std::string YamlSection::text(const std::string& key, const std::string& fallback) const {
  const YAML::Node value = child(key);
  if (!value.IsDefined() || value.IsNull()) {
    record(key, fallback);
    return fallback;
  }
  if (!value.IsScalar() || value.Scalar().empty()) {
    throw error(key, "expected a non-empty string, got " + describeNode(value));
  }
  record(key, value.Scalar());
  return value.Scalar();
}

std::string YamlSection::choice(const std::string& key, const std::string& fallback,
                                const std::vector<std::string>& choices) const {
  const YAML::Node value = child(key);
  if (!value.IsDefined() || value.IsNull()) {
    record(key, fallback);
    return fallback;
  }
  if (value.IsScalar()) {
    for (const std::string& c : choices) {
      if (value.Scalar() != c) continue;
      record(key, c);
      return c;
    }
  }
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + c;
  throw error(key, "expected one of {" + list + "}, got " + describeNode(value));
}

std::vector<double> YamlSection::numbers(const std::string& key, const std::vector<double>& fallback,
                                         Range range) const {
  const YAML::Node value = child(key);
  YAML::Node recorded(YAML::NodeType::Sequence);
  recorded.SetStyle(YAML::EmitterStyle::Flow);
  if (!value.IsDefined() || value.IsNull()) {
    for (double v : fallback) recorded.push_back(exactNumberText(v));
    expanded_[key] = recorded;
    return fallback;
  }
  const std::string expected =
      "expected a list of " + std::to_string(fallback.size()) + " numbers, each " + range.describe();
  if (!value.IsSequence() || value.size() != fallback.size()) {
    throw error(key, expected + ", got " + describeNode(value) +
                         (value.IsSequence() ? " of " + std::to_string(value.size()) : ""));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string item_path = keyPath(key) + "[" + std::to_string(i) + "]";
    const double v = toNumber(value[i], item_path);
    if (!range.contains(v)) throw errorAt(item_path, expected + ", got " + formatNumber(v));
    out.push_back(v);
    recorded.push_back(exactNumberText(v));
  }
  expanded_[key] = recorded;
  return out;
}

YamlSection YamlSection::section(const std::string& key) const {
  if (!expanded_[key].IsMap()) expanded_[key] = YAML::Node(YAML::NodeType::Map);
  return YamlSection(child(key), origins_, keyPath(key), expanded_[key]);
}

std::vector<YamlSection> YamlSection::list(const std::string& key) const {
  const YAML::Node value = child(key);
  std::vector<YamlSection> items;
  YAML::Node recorded(YAML::NodeType::Sequence);
  expanded_[key] = recorded;
  if (!value.IsDefined() || value.IsNull() || value.size() == 0) recorded.SetStyle(YAML::EmitterStyle::Flow);
  if (!value.IsDefined() || value.IsNull()) return items;
  if (!value.IsSequence()) throw error(key, "expected a list, got " + describeNode(value));
  for (std::size_t i = 0; i < value.size(); ++i) {
    YAML::Node item(YAML::NodeType::Map);
    recorded.push_back(item);
    items.push_back(YamlSection(value[i], origins_, keyPath(key) + "[" + std::to_string(i) + "]", item));
    if (!value[i].IsMap()) throw items.back().error("", "expected a mapping");
  }
  return items;
}

void YamlSection::finish() const {
  if (!node_.IsMap()) return;
  for (const auto& entry : node_) {
    const std::string key = entry.first.as<std::string>();
    if (consumed_->count(key)) continue;
    std::string known;
    for (const std::string& k : *consumed_) known += (known.empty() ? "" : ", ") + k;
    throw error(key, "unknown key; expected one of {" + known + "}");
  }
}

YAML::Node loadYamlFile(const std::string& file) {
  try {
    YAML::Node root = YAML::LoadFile(file);
    if (root.IsNull()) return YAML::Node(YAML::NodeType::Map);
    return root;
  } catch (const YAML::BadFile&) {
    throw ConfigError(file, "", "cannot open the file: expected a readable YAML scenario");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(file, "", std::string("not valid YAML (") + e.what() + ")");
  }
}

namespace {

/// Merges `layer` into `into` (both mappings): see loadLayers().
void mergeInto(YAML::Node into, const YAML::Node& layer, const std::string& path, const ConfigOrigin& origin,
               ConfigOrigins& origins) {
  for (const auto& entry : layer) {
    const std::string key = entry.first.as<std::string>();
    const std::string key_path = path.empty() ? key : path + "." + key;
    YAML::Node existing = into[key];
    if (existing.IsMap() && entry.second.IsMap()) {
      mergeInto(existing, entry.second, key_path, origin, origins);
    } else {
      into[key] = YAML::Clone(entry.second);
      origins.set(key_path, origin);
    }
  }
}

}  // namespace

LayeredDocument loadLayers(const std::vector<std::string>& files, const std::vector<std::string>& overrides) {
  if (files.empty()) throw ConfigError("--config", "", "expected at least one scenario file");
  LayeredDocument document{YAML::Node(YAML::NodeType::Map),
                           std::make_shared<ConfigOrigins>(ConfigOrigin{files.front(), ""})};
  for (const std::string& file : files) {
    const YAML::Node layer = loadYamlFile(file);
    if (!layer.IsMap()) throw ConfigError(file, "", "expected a mapping of scenario keys at the top level");
    const std::string folder = std::filesystem::path(file).parent_path().string();
    mergeInto(document.root, layer, "", ConfigOrigin{file, folder.empty() ? "." : folder}, *document.origins);
  }
  for (const std::string& assignment : overrides) applyOverride(document, assignment);
  return document;
}

void applyOverride(LayeredDocument& document, const std::string& assignment) {
  YAML::Node& root = document.root;
  const std::string origin = document.origins->of("").label + " (--set " + assignment + ")";
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError(origin, "", "expected --set key.path=value");
  }
  const std::string path = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::ParserException& e) {
    throw ConfigError(origin, path, std::string("value is not valid YAML (") + e.what() + ")");
  }
  std::vector<std::string> parts;
  std::stringstream stream(path);
  for (std::string part; std::getline(stream, part, '.');) {
    if (part.empty()) throw ConfigError(origin, path, "empty component in the key path");
    parts.push_back(part);
  }
  // Walk with fresh handles: assigning to a YAML::Node handle would overwrite
  // the node it refers to, not rebind it.
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (next.IsDefined() && !next.IsNull() && !next.IsMap()) {
      throw ConfigError(origin, path, "'" + parts[i] + "' is not a mapping, cannot set a key inside it");
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
  document.origins->set(path, ConfigOrigin{origin, ""});
}

}  // namespace ugv
