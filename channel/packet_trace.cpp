#include "channel/packet_trace.hpp"

#include <climits>
#include <cstdlib>

namespace ugv {
namespace {

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
}

/// A whole number in [0, max], or -1.
long wholeNumber(const std::string& cell, long max) {
  if (cell.empty() || cell.find_first_not_of("0123456789") != std::string::npos || cell.size() > 9) return -1;
  const long value = std::strtol(cell.c_str(), nullptr, 10);
  return value <= max ? value : -1;
}

}  // namespace

std::vector<PacketTraceRow> parsePacketTrace(std::istream& in) {
  std::string line;
  int number = 1;
  if (!std::getline(in, line) || trimmed(line) != "dropped,delay_slots") {
    throw PacketTraceError(1, "expected the header 'dropped,delay_slots'");
  }
  std::vector<PacketTraceRow> rows;
  while (std::getline(in, line)) {
    ++number;
    const std::string text = trimmed(line);
    if (text.empty()) continue;
    const auto comma = text.find(',');
    if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos) {
      throw PacketTraceError(number, "expected two cells 'dropped,delay_slots', got '" + text + "'");
    }
    const std::string dropped = trimmed(text.substr(0, comma));
    const std::string delay = trimmed(text.substr(comma + 1));
    const long drop = wholeNumber(dropped, 1);
    if (drop < 0) throw PacketTraceError(number, "expected dropped 0 or 1, got '" + dropped + "'");
    const long slots = delay.empty() && drop == 1 ? 0 : wholeNumber(delay, 100000);
    if (slots < 0) {
      throw PacketTraceError(number, "expected delay_slots a whole number of slots in [0, 100000], got '" + delay + "'");
    }
    rows.push_back(PacketTraceRow{drop == 1, static_cast<int>(slots)});
  }
  if (rows.empty()) throw PacketTraceError(number, "expected at least one packet row after the header");
  return rows;
}

}  // namespace ugv
