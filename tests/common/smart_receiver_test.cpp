// The smart receiver of Algorithm 1: freshest packet by generation slot, age
// of information, and what it does with late, duplicate and future packets.
#include <gtest/gtest.h>

#include "common/smart_receiver.hpp"

namespace ugv {
namespace {

struct Packet {
  Slot generation_slot = 0;
  int payload = 0;
};

TEST(SmartReceiver, EmptyHasNoPacketAndNoAge) {
  SmartReceiver<Packet> receiver;
  EXPECT_EQ(receiver.freshest(), nullptr);
  EXPECT_FALSE(receiver.ageOfInformation(5).has_value());
}

TEST(SmartReceiver, AgeGrowsByOneEachSlotWithoutFresherPackets) {
  SmartReceiver<Packet> receiver;
  EXPECT_EQ(receiver.offer({3, 30}, 5), ReceiveStatus::kAccepted);
  EXPECT_EQ(receiver.ageOfInformation(5), 2);
  EXPECT_EQ(receiver.ageOfInformation(6), 3);
  EXPECT_EQ(receiver.ageOfInformation(9), 6);
}

TEST(SmartReceiver, OutOfOrderDeliveryKeepsTheFreshest) {
  // Sent at 4, 5, 6 with delays 3, 0, 1: delivered at 7, 5, 7.
  SmartReceiver<Packet> receiver;
  EXPECT_EQ(receiver.offer({5, 50}, 5), ReceiveStatus::kAccepted);
  EXPECT_EQ(receiver.offer({6, 60}, 7), ReceiveStatus::kAccepted);
  EXPECT_EQ(receiver.offer({4, 40}, 7), ReceiveStatus::kStale);
  ASSERT_NE(receiver.freshest(), nullptr);
  EXPECT_EQ(receiver.freshest()->payload, 60);
  EXPECT_EQ(receiver.ageOfInformation(7), 1);
  EXPECT_EQ(receiver.stale(), 1);
}

TEST(SmartReceiver, DuplicatesNeverReplaceTheHeldPacket) {
  SmartReceiver<Packet> receiver;
  receiver.offer({8, 1}, 8);
  EXPECT_EQ(receiver.offer({8, 2}, 9), ReceiveStatus::kDuplicate);
  EXPECT_EQ(receiver.freshest()->payload, 1);
  EXPECT_EQ(receiver.duplicates(), 1);
  EXPECT_EQ(receiver.accepted(), 1);
}

TEST(SmartReceiver, PacketsFromTheFutureAreRejected) {
  SmartReceiver<Packet> receiver;
  receiver.offer({2, 1}, 2);
  EXPECT_EQ(receiver.offer({10, 2}, 3), ReceiveStatus::kFromFuture);
  EXPECT_EQ(receiver.freshest()->generation_slot, 2);
  EXPECT_EQ(receiver.rejectedFromFuture(), 1);
}

}  // namespace
}  // namespace ugv
