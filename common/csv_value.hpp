// One value of a CSV file as this project writes it: doubles in shortest
// round-trip form, integers in decimal, bools as 0/1, absent optionals
// empty, text without separators. Every value parses back exactly, so a run
// rebuilt from its files (ugv_merge from the parts, a reader of
// trajectory.csv) has the very numbers that were written.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace ugv {

namespace csv {

std::string format(double value);
std::string format(std::int64_t value);
std::string format(int value);
std::string format(bool value);
/// Throws std::invalid_argument if `value` contains a comma or a line break.
std::string format(const std::string& value);
template <typename T>
std::string format(const std::optional<T>& value) {
  return value ? format(*value) : std::string();
}

/// Each throws std::invalid_argument unless all of `text` is a value.
void parse(const std::string& text, double& value);
void parse(const std::string& text, std::int64_t& value);
void parse(const std::string& text, int& value);
void parse(const std::string& text, bool& value);
void parse(const std::string& text, std::string& value);
template <typename T>
void parse(const std::string& text, std::optional<T>& value) {
  value.reset();
  if (text.empty()) return;
  T v{};
  parse(text, v);
  value = v;
}

}  // namespace csv

}  // namespace ugv
