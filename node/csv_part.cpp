#include "node/csv_part.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace ugv {

namespace csv {

std::string format(double value) { return fmt::format("{}", value); }
std::string format(std::int64_t value) { return std::to_string(value); }
std::string format(int value) { return std::to_string(value); }
std::string format(bool value) { return value ? "1" : "0"; }

std::string format(const std::string& value) {
  if (value.find_first_of(",\r\n") != std::string::npos) {
    throw std::invalid_argument("CSV text field contains a separator: '" + value + "'");
  }
  return value;
}

namespace {

[[noreturn]] void malformed(const std::string& text, const char* what) {
  throw std::invalid_argument("'" + text + "' is not " + what);
}

}  // namespace

void parse(const std::string& text, double& value) {
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  // ERANGE on a subnormal is fine: strtod still returns the exact value.
  if (text.empty() || end != text.c_str() + text.size()) malformed(text, "a number");
}

void parse(const std::string& text, std::int64_t& value) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) malformed(text, "an integer");
  value = v;
}

void parse(const std::string& text, int& value) {
  std::int64_t v = 0;
  parse(text, v);
  if (v < INT32_MIN || v > INT32_MAX) malformed(text, "a 32-bit integer");
  value = static_cast<int>(v);
}

void parse(const std::string& text, bool& value) {
  if (text != "0" && text != "1") malformed(text, "0 or 1");
  value = text == "1";
}

void parse(const std::string& text, std::string& value) { value = text; }

}  // namespace csv

namespace {

std::string csvLine(const std::vector<std::string>& fields) {
  std::string line;
  for (const std::string& field : fields) line += (line.empty() ? "" : ",") + field;
  return line + '\n';
}

/// True when `path` starts with `header`; then cuts a partial last line.
bool prepareResume(const std::string& path, const std::string& header) {
  std::ifstream in(path, std::ios::binary);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (text.compare(0, header.size(), header) != 0) return false;
  std::filesystem::resize_file(path, text.rfind('\n') + 1);
  return true;
}

}  // namespace

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns, bool resume) : path_(path) {
  const bool append = resume && prepareResume(path, csvLine(columns));
  file_.reset(std::fopen(path.c_str(), append ? "a" : "w"));
  if (!file_) throw std::runtime_error("cannot open " + path + " for writing");
  if (!append) writeRow(columns);
}

void CsvWriter::writeRow(const std::vector<std::string>& fields) {
  const std::string line = csvLine(fields);
  // One fwrite and a flush per row: a killed process leaves whole rows.
  if (std::fwrite(line.data(), 1, line.size(), file_.get()) != line.size() || std::fflush(file_.get()) != 0) {
    throw std::runtime_error("cannot write " + path_);
  }
}

CsvTable readCsv(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error("cannot read " + path);
  const std::string text{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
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
