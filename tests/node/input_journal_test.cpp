// The lock-step input journal: records read back exactly, slot by slot and
// across incarnations; a partial last record (a kill mid-write) and anything
// after a corrupted one are ignored; a file is never overwritten.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "common/dds/topics.hpp"
#include "node/input_journal.hpp"

namespace ugv {
namespace {

std::string freshDir(const std::string& name) {
  const std::string dir = std::string(UGV_BINARY_DIR) + "/input_journal_test_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string bytesOf(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

TEST(InputJournal, RecordsReadBackExactlyInTheNextIncarnation) {
  const std::string dir = freshDir("roundtrip");
  {
    InputJournal first(dir, "inputs.journal", 1);
    EXPECT_EQ(first.recordedEnd(), 0);
    first.append(0, std::string("a\0b", 3));
    first.append(1, std::nullopt);  // a slot whose packet was refused
    first.append(2, std::string(5000, 'x'));
  }
  InputJournal second(dir, "inputs.journal", 2);
  ASSERT_EQ(second.recordedEnd(), 3);
  EXPECT_EQ(*second.recorded(0), std::string("a\0b", 3));
  EXPECT_FALSE(second.recorded(1)->has_value());
  EXPECT_EQ(*second.recorded(2), std::string(5000, 'x'));
  EXPECT_EQ(second.recorded(3), nullptr);
  second.append(3, std::string("d"));
  // A third incarnation joins both earlier files by slot.
  InputJournal third(dir, "inputs.journal", 3);
  EXPECT_EQ(third.recordedEnd(), 4);
  EXPECT_EQ(*third.recorded(3), "d");
  EXPECT_TRUE(std::filesystem::exists(dir + "/inputs.2.journal"));
  EXPECT_THROW(InputJournal(dir, "inputs.journal", 3), std::runtime_error) << "never overwrites a file";
}

TEST(InputJournal, APartialOrCorruptedRecordEndsWhatIsRead) {
  const std::string dir = freshDir("partial");
  {
    InputJournal journal(dir, "inputs.journal", 1);
    for (Slot k = 0; k < 4; ++k) journal.append(k, std::string(10, static_cast<char>('a' + k)));
  }
  const std::string path = dir + "/inputs.journal";
  const std::string whole = bytesOf(path);
  const std::size_t record = whole.size() / 4;  // 8 + 1 + 4 + 10 + 8 bytes each
  ASSERT_EQ(record, 31u);
  // Killed in the middle of the last write.
  std::ofstream(path, std::ios::binary | std::ios::trunc) << whole.substr(0, 3 * record + 17);
  EXPECT_EQ(InputJournal::readFile(path).size(), 3u);
  // One flipped byte in the second record's packet: only the first counts.
  std::string flipped = whole;
  flipped[record + 20] ^= 1;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << flipped;
  EXPECT_EQ(InputJournal::readFile(path).size(), 1u);
}

TEST(InputJournal, APacketsCdrBytesGiveThePacketBack) {
  ugv_msgs::ControlPacket packet;
  packet.header().generation_slot(42);
  packet.header().sequence_number(7);
  packet.inputs(std::vector<ugv_msgs::Input>(100));
  packet.inputs()[3].omega(0.1 + 0.2);  // exact bits, not a printed value
  packet.solver_status(3);
  const std::optional<ugv_msgs::ControlPacket> back = fromCdr<ugv_msgs::ControlPacket>(toCdr(packet));
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(*back, packet);
  EXPECT_FALSE(fromCdr<ugv_msgs::ControlPacket>(toCdr(packet).substr(0, 20)).has_value());
}

}  // namespace
}  // namespace ugv
