// A digest per top-level key of a run's effective configuration
// (ScenarioConfig::effective_yaml), carried in every peer status so that a
// process hearing a peer of another run id can say where the two
// configurations differ ("seed", "controller", ...), instead of only that
// they do. The run id hashes the whole text; these hash each top-level
// key's value as emitted, so two configurations that differ in one key
// differ in that key's digest only. Plain yaml-cpp, no DDS.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ugv {

struct KeyDigest {
  std::string key;
  std::uint64_t digest = 0;
};

/// In the order of the keys in the text.
using ConfigDigests = std::vector<KeyDigest>;

/// The digest of every top-level key of `effective_yaml` (a YAML map).
/// Throws std::invalid_argument if the text is not a map.
ConfigDigests configDigests(const std::string& effective_yaml);

/// The keys whose digests differ between `a` and `b`, and those only one
/// of them has, in `a`'s order then `b`'s.
std::vector<std::string> differingKeys(const ConfigDigests& a, const ConfigDigests& b);

}  // namespace ugv
