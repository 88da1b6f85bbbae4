// A part as every incarnation of its process wrote it (node/incarnation.hpp):
// <part>.csv, <part>.2.csv, ... read and joined by slot, for ugv_merge.
//
// Within one file slots must increase (else: malformed, std::runtime_error).
// Two incarnations may both hold a slot (e.g. every process restarted from
// slot 0 into the same folder): their rows must then agree on every column
// that is a function of (config, seed), i.e. all but the wall-clock ones
// (kWallClockColumns); the first incarnation's row is kept. Rows that
// disagree are a PartConflict: the folder mixes runs that cannot be merged.
#pragma once

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/types.hpp"
#include "node/csv_part.hpp"
#include "node/incarnation.hpp"

namespace ugv {

/// Columns measured on the wall clock: they differ between two runs of the
/// same slot and are left out of the comparison.
inline const std::vector<std::string> kWallClockColumns = {"compute_ms", "guide_ms", "guide_wait_ms"};

/// Two incarnations hold different rows for one slot.
class PartConflict : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Inclusive slot ranges [first, last].
using SlotRanges = std::vector<std::pair<Slot, Slot>>;

template <typename Part>
struct PartHistory {
  std::map<Slot, Part> rows;  ///< by slot, over every incarnation
  /// Incarnation -> its first slot, for every incarnation with a row.
  std::map<int, Slot> starts;
  bool truncated = false;  ///< some file ended in a partial line (ignored)
  bool found = false;      ///< at least one file of the part exists

  const Part* at(Slot k) const {
    const auto it = rows.find(k);
    return it == rows.end() ? nullptr : &it->second;
  }
  /// The first slot from 0 without a row (the length of the gap-free prefix).
  Slot prefix() const {
    Slot k = 0;
    while (rows.count(k) != 0) ++k;
    return k;
  }
  /// The slots in [0, end) without a row.
  SlotRanges gaps(Slot end) const {
    SlotRanges ranges;
    for (Slot k = 0; k < end; ++k) {
      if (rows.count(k) != 0) continue;
      if (!ranges.empty() && ranges.back().second == k - 1) {
        ranges.back().second = k;
      } else {
        ranges.emplace_back(k, k);
      }
    }
    return ranges;
  }
};

/// The fields of `part` that must agree between incarnations, as text.
template <typename Part>
std::vector<std::string> reproducibleFields(const Part& part) {
  std::vector<std::string> fields;
  Part::fields(part, [&](const char* name, const auto& value) {
    if (std::find(kWallClockColumns.begin(), kWallClockColumns.end(), name) == kWallClockColumns.end()) {
      fields.push_back(csv::format(value));
    }
  });
  return fields;
}

/// Reads every incarnation of Part in `directory`. Throws std::runtime_error
/// for a malformed file, PartConflict for disagreeing incarnations.
template <typename Part>
PartHistory<Part> readPartHistory(const std::string& directory) {
  PartHistory<Part> history;
  for (const IncarnationFile& file : incarnationsOf(directory, Part::kFile)) {
    history.found = true;
    bool truncated = false;
    std::vector<Part> rows = readPartFile<Part>(file.path, &truncated);
    history.truncated |= truncated;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (i > 0 && rows[i].slot <= rows[i - 1].slot) {
        throw std::runtime_error(file.path + ":" + std::to_string(i + 2) + ": slot " + std::to_string(rows[i].slot) +
                                 " after slot " + std::to_string(rows[i - 1].slot));
      }
      if (i == 0) history.starts[file.incarnation] = rows[i].slot;
      const auto [it, inserted] = history.rows.emplace(rows[i].slot, rows[i]);
      if (!inserted && reproducibleFields(it->second) != reproducibleFields(rows[i])) {
        throw PartConflict(file.path + ": slot " + std::to_string(rows[i].slot) +
                           " differs from an earlier incarnation's row of the same slot");
      }
    }
  }
  return history;
}

}  // namespace ugv
