// The per-slot CSV files ("parts") each distributed process writes to its
// --out folder, one row per finished slot, and ugv_merge joins by slot.
//
// A part is a struct with a static `kFile` name and a static
// `fields(self, f)` that calls f(column_name, member) once per column, in
// order; that single list defines the header, the writing and the parsing
// (see run_parts.hpp). Values are written so that they parse back exactly
// (common/csv_value.hpp).
//
// Rows are written with one write and flushed to the OS one by one, so a
// process that is killed leaves every finished row and at most one partial
// last line, which readPart() ignores. A restarted process writes a file of
// its own (node/incarnation.hpp) and never touches an earlier one's.
#pragma once

#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "common/csv_value.hpp"
#include "node/incarnation.hpp"

namespace ugv {

/// Writes one CSV file: the header at construction, then flushed rows.
/// Movable, not copyable.
class CsvWriter {
 public:
  /// Creates `path`, which must not exist yet (nothing written earlier is
  /// ever overwritten: see node/incarnation.hpp), and writes the header;
  /// throws std::runtime_error naming it on failure.
  CsvWriter(const std::string& path, const std::vector<std::string>& columns);
  /// Appends one row and flushes it; throws std::runtime_error on failure.
  void writeRow(const std::vector<std::string>& fields);

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::string path_;
  std::unique_ptr<std::FILE, FileCloser> file_;
};

/// A CSV file as read back: complete lines only.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  bool truncated = false;  ///< the file ended in a partial line, ignored
};

/// Reads `path`; throws std::runtime_error if it cannot be read or is empty.
CsvTable readCsv(const std::string& path);

template <typename Part>
std::vector<std::string> partColumns() {
  std::vector<std::string> columns;
  Part part;
  Part::fields(part, [&](const char* name, const auto&) { columns.emplace_back(name); });
  return columns;
}

/// Writes the rows of one part into `directory`, in the file of the
/// process's incarnation (incarnationFile(Part::kFile, incarnation)).
template <typename Part>
class PartWriter {
 public:
  PartWriter(const std::string& directory, int incarnation)
      : writer_(directory + "/" + incarnationFile(Part::kFile, incarnation), partColumns<Part>()) {}

  /// Appends `record` (a Part is a record with a file name).
  template <typename Record>
  void write(const Record& record) {
    static_assert(std::is_base_of_v<Record, Part>, "the record of this part");
    std::vector<std::string> fields;
    Part::fields(record, [&](const char*, const auto& value) { fields.push_back(csv::format(value)); });
    writer_.writeRow(fields);
  }

 private:
  CsvWriter writer_;
};

/// The rows of the part file `path`, in file order. Throws
/// std::runtime_error naming the file and line on a header mismatch or a
/// malformed complete line.
template <typename Part>
std::vector<Part> readPartFile(const std::string& path, bool* truncated = nullptr) {
  const CsvTable table = readCsv(path);
  if (table.columns != partColumns<Part>()) throw std::runtime_error(path + ": unexpected header");
  std::vector<Part> parts;
  for (std::size_t line = 0; line < table.rows.size(); ++line) {
    const std::vector<std::string>& row = table.rows[line];
    if (row.size() != table.columns.size()) {
      throw std::runtime_error(path + ":" + std::to_string(line + 2) + ": wrong number of fields");
    }
    Part part;
    std::size_t i = 0;
    try {
      Part::fields(part, [&](const char*, auto& value) { csv::parse(row[i++], value); });
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(path + ":" + std::to_string(line + 2) + ": " + e.what());
    }
    parts.push_back(part);
  }
  if (truncated != nullptr) *truncated = table.truncated;
  return parts;
}

/// The rows of `directory`/Part::kFile (incarnation 1), in file order.
template <typename Part>
std::vector<Part> readPart(const std::string& directory, bool* truncated = nullptr) {
  return readPartFile<Part>(directory + "/" + Part::kFile, truncated);
}

}  // namespace ugv
