#include "common/csv_value.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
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

}  // namespace ugv
