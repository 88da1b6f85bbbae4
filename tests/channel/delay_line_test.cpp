// DelayLine release rules, and its use with LinkEmulator for the paper's
// "sent at slot k with delay d, delivered at slot k + d" rule.
#include "channel/delay_line.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "channel/link_emulator.hpp"

namespace ugv {
namespace {

using Strings = std::vector<std::string>;

TEST(DelayLine, ReleasesNothingBeforeItsDueSlot) {
  DelayLine<std::string> line;
  line.push("a", 5);
  for (Slot now = 0; now < 5; ++now) EXPECT_TRUE(line.popDue(now).empty());
  EXPECT_EQ(line.pending(), 1u);
  EXPECT_EQ(line.popDue(5), Strings{"a"});
  EXPECT_EQ(line.pending(), 0u);
  EXPECT_TRUE(line.popDue(6).empty());
}

TEST(DelayLine, OutOfOrderDueSlotsComeOutByDueSlot) {
  DelayLine<std::string> line;
  line.push("due7", 7);
  line.push("due3", 3);
  line.push("due5", 5);
  EXPECT_EQ(line.popDue(10), (Strings{"due3", "due5", "due7"}));
}

TEST(DelayLine, SameDueSlotKeepsPushOrder) {
  DelayLine<std::string> line;
  line.push("first", 4);
  line.push("early", 2);
  line.push("second", 4);
  line.push("third", 4);
  EXPECT_EQ(line.popDue(3), Strings{"early"});
  EXPECT_EQ(line.popDue(4), (Strings{"first", "second", "third"}));
}

TEST(DelayLine, OverduePayloadsComeOutAtTheNextPop) {
  DelayLine<std::string> line;
  line.push("late", 2);
  line.push("later", 8);
  EXPECT_EQ(line.popDue(6), Strings{"late"});
  EXPECT_EQ(line.pending(), 1u);
}

TEST(DelayLine, HoldsMoveOnlyPayloads) {
  DelayLine<std::unique_ptr<int>> line;
  line.push(std::make_unique<int>(42), 1);
  std::vector<std::unique_ptr<int>> due = line.popDue(1);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(*due[0], 42);
}

// Packets sent once per slot through an emulated link arrive exactly at
// send slot + delay, and dropped packets never arrive.
TEST(DelayLine, DeliversLinkPacketsAtSendSlotPlusDelay) {
  LinkOptions options;
  options.snr_db = 10.0;
  options.max_delay_slots = 5;
  LinkEmulator link(options, 7, "s2c");
  struct Sent {
    Slot sent;
    Slot due;
  };
  DelayLine<Sent> line;
  long delivered = 0;
  constexpr Slot kSlots = 2000;
  for (Slot now = 0; now < kSlots + options.max_delay_slots; ++now) {
    if (now < kSlots) {
      const PacketFate fate = link.transmit();
      const Slot due = now + fate.delay_slots;
      if (!fate.dropped) line.push(Sent{now, due}, due);
    }
    for (const Sent& packet : line.popDue(now)) {
      EXPECT_EQ(packet.due, now);
      EXPECT_LE(now - packet.sent, options.max_delay_slots);
      ++delivered;
    }
  }
  EXPECT_EQ(line.pending(), 0u);
  EXPECT_EQ(delivered, link.stats().packets - link.stats().dropped);
}

}  // namespace
}  // namespace ugv
