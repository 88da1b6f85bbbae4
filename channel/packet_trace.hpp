// A measured link replayed packet by packet: one row per packet in send
// order, (dropped, delay_slots), wrapping to the first row after the last.
//
// The file format is CSV with the header `dropped,delay_slots`; dropped is
// 0 or 1, delay_slots a whole number of slots >= 0 (empty on a dropped row
// means 0). A dropped row's delay is replayed as given too, so the drop and
// delay columns of trajectory.csv are the trace's.
#pragma once

#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ugv {

struct PacketTraceRow {
  bool dropped = false;
  int delay_slots = 0;
};

/// A malformed trace: the 1-based line and what is wrong with it.
class PacketTraceError : public std::runtime_error {
 public:
  PacketTraceError(int line, const std::string& problem)
      : std::runtime_error("line " + std::to_string(line) + ": " + problem), line_(line) {}
  int line() const { return line_; }

 private:
  int line_;
};

/// Parses a whole trace; at least one row. Throws PacketTraceError.
std::vector<PacketTraceRow> parsePacketTrace(std::istream& in);

}  // namespace ugv
