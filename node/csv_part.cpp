#include "node/csv_part.hpp"

#include <cerrno>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "common/file_text.hpp"

namespace ugv {

namespace {

std::string csvLine(const std::vector<std::string>& fields) {
  std::string line;
  for (const std::string& field : fields) line += (line.empty() ? "" : ",") + field;
  return line + '\n';
}

}  // namespace

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns) : path_(path) {
  // "x": exclusive creation; an existing file is never truncated.
  file_.reset(std::fopen(path.c_str(), "wx"));
  if (!file_) {
    throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno) +
                             (errno == EEXIST ? " (written by an earlier process; never overwritten)" : ""));
  }
  writeRow(columns);
}

void CsvWriter::writeRow(const std::vector<std::string>& fields) {
  const std::string line = csvLine(fields);
  // One fwrite and a flush per row: a killed process leaves whole rows.
  if (std::fwrite(line.data(), 1, line.size(), file_.get()) != line.size() || std::fflush(file_.get()) != 0) {
    throw std::runtime_error("cannot write " + path_);
  }
}

CsvTable readCsv(const std::string& path) {
  const std::optional<std::string> contents = readFileText(path);
  if (!contents) throw std::runtime_error("cannot read " + path);
  const std::string& text = *contents;
  CsvTable table;
  std::size_t start = 0;
  bool header = true;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) {
      table.truncated = true;
      break;
    }
    std::vector<std::string> fields;
    std::stringstream line(text.substr(start, end - start));
    for (std::string field; std::getline(line, field, ',');) fields.push_back(field);
    if (end > start && text[end - 1] == ',') fields.emplace_back();
    if (header) {
      table.columns = std::move(fields);
      header = false;
    } else {
      table.rows.push_back(std::move(fields));
    }
    start = end + 1;
  }
  if (header) throw std::runtime_error(path + " has no header line");
  return table;
}

}  // namespace ugv
