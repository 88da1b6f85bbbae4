// One part of a lock-step process and the packet it publishes per slot,
// resumed after a restart (docs/distributed.md, "Restarts"): a rejoining
// incarnation (Node::rejoining()) runs its slot loop from slot 0 again over
// its recorded inputs (node/inbox.hpp), and for the slots its earlier
// incarnations finished (the part's gap-free rows, node/part_history.hpp)
//
//  - writes no row, but checks that the replay gave the row they wrote,
//    every column but the wall-clock ones: a replay that went elsewhere
//    ends the process (ReplayDiverged) instead of writing another run;
//  - publishes only the packet of the last such slot: it may not have
//    reached its reader before the kill (a reader that has it drops it as a
//    re-send), and the earlier ones have.
//
// From the first slot they did not finish on it writes and publishes as
// any process. A process that is not rejoining writes and publishes every
// slot.
#pragma once

#include <stdexcept>
#include <string>

#include "node/csv_part.hpp"
#include "node/node.hpp"
#include "node/part_history.hpp"

namespace ugv {

/// A replayed slot's row differs from the one an earlier incarnation wrote.
class ReplayDiverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

template <typename Part>
class ResumedPart {
 public:
  explicit ResumedPart(const Node& node)
      : earlier_(node.rejoining() ? readPartHistory<Part>(node.outDir()) : PartHistory<Part>{}),
        finished_(earlier_.prefix()),
        writer_(node.outDir(), node.incarnation()) {}

  /// The slots the earlier incarnations finished: 0..finished() - 1.
  Slot finished() const { return finished_; }
  /// Whether slot k's packet is published.
  bool publishes(Slot k) const { return k + 1 >= finished_; }

  /// Writes slot k's row (k from 0 up, one call per slot), or checks it
  /// against the earlier incarnations' (throws ReplayDiverged).
  template <typename Record>
  void write(Slot k, const Record& record) {
    if (k >= finished_) {
      writer_.write(record);
      return;
    }
    Part replayed;
    static_cast<Record&>(replayed) = record;
    if (reproducibleFields(replayed) != reproducibleFields(*earlier_.at(k))) {
      throw ReplayDiverged(std::string(Part::kFile) + ": the replay of slot " + std::to_string(k) +
                           " gave another row than the earlier incarnation wrote (its journal and part disagree)");
    }
  }

 private:
  PartHistory<Part> earlier_;
  Slot finished_;
  PartWriter<Part> writer_;
};

}  // namespace ugv
