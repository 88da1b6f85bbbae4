// What a lock-step process took from one of its inbound topics, slot by
// slot, so that a restarted incarnation can rebuild its state by replaying
// it (docs/distributed.md, "Restarts"): the process's algorithms are
// functions of the configuration, the seed and these inputs, so running its
// slot loop again over them gives the same state, random streams included,
// and the same rows and packets.
//
// One file per topic and incarnation beside the part files,
// `<topic>.journal` (incarnation n > 1: `<topic>.<n>.journal`,
// node/incarnation.hpp), one record per slot, appended in slot order before
// the input is used:
//
//   int64 slot | uint8 has_packet | uint32 length | length bytes (the
//   packet's CDR encoding) | uint64 checksum (FNV-1a of everything before)
//
// little-endian, written with one write() each, so a killed process leaves
// whole records and at most one partial last one, which the checksum (or
// the length) shows and a reader ignores, as it ignores everything after
// it. No fsync: it survives the process, not the host. An incarnation
// records only the slots it took live; a reader joins every earlier
// incarnation's records by slot (the first one of a slot is kept).
#pragma once

#include <map>
#include <optional>
#include <string>

#include "common/types.hpp"

namespace ugv {

/// One slot's input: the packet's bytes, or none (the packet of the slot
/// was refused, and the slot went on without it).
using JournalRecord = std::optional<std::string>;

class InputJournal {
 public:
  /// Reads the records of incarnations 1..incarnation-1 of `name` (e.g.
  /// "sensor_frames.journal") in `directory`, and creates this
  /// incarnation's file (which must not exist). Throws std::runtime_error
  /// naming the file if it cannot.
  InputJournal(const std::string& directory, const std::string& name, int incarnation);
  ~InputJournal();
  InputJournal(const InputJournal&) = delete;
  InputJournal& operator=(const InputJournal&) = delete;

  /// The record of slot k of an earlier incarnation, if k < recordedEnd().
  const JournalRecord* recorded(Slot k) const;
  /// The first slot from 0 without an earlier record: the slots to replay.
  Slot recordedEnd() const { return recorded_end_; }
  /// Appends slot k's record to this incarnation's file; throws
  /// std::runtime_error on a failed or short write.
  void append(Slot k, const JournalRecord& record);

  /// The records of one journal file, by slot (whole records only).
  static std::map<Slot, JournalRecord> readFile(const std::string& path);

 private:
  std::map<Slot, JournalRecord> earlier_;
  Slot recorded_end_ = 0;
  std::string path_;
  int fd_ = -1;
};

}  // namespace ugv
