// Parsing a packet trace: the rows as written, and every malformed file
// rejected with its line and problem.
#include "channel/packet_trace.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace ugv {
namespace {

std::vector<PacketTraceRow> parse(const std::string& text) {
  std::istringstream in(text);
  return parsePacketTrace(in);
}

int failingLine(const std::string& text) {
  try {
    parse(text);
  } catch (const PacketTraceError& e) {
    return e.line();
  }
  return 0;
}

TEST(PacketTrace, ReadsRowsInOrder) {
  const auto rows = parse("dropped,delay_slots\n0,3\n1,\n1,2\n\n0, 0\r\n");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_FALSE(rows[0].dropped);
  EXPECT_EQ(rows[0].delay_slots, 3);
  EXPECT_TRUE(rows[1].dropped);
  EXPECT_EQ(rows[1].delay_slots, 0);
  EXPECT_TRUE(rows[2].dropped);
  EXPECT_EQ(rows[2].delay_slots, 2);  // replayed as given
  EXPECT_FALSE(rows[3].dropped);
}

TEST(PacketTrace, NamesTheLineOfEachProblem) {
  EXPECT_EQ(failingLine(""), 1);
  EXPECT_EQ(failingLine("delay_slots,dropped\n0,1\n"), 1);
  EXPECT_EQ(failingLine("dropped,delay_slots\n"), 1);          // no rows
  EXPECT_EQ(failingLine("dropped,delay_slots\n0,1\n2,0\n"), 3);  // dropped not 0/1
  EXPECT_EQ(failingLine("dropped,delay_slots\n0,-1\n"), 2);
  EXPECT_EQ(failingLine("dropped,delay_slots\n0,1.5\n"), 2);
  EXPECT_EQ(failingLine("dropped,delay_slots\n0,\n"), 2);  // a delivered row needs its delay
  EXPECT_EQ(failingLine("dropped,delay_slots\n0,1,2\n"), 2);
  EXPECT_EQ(failingLine("dropped,delay_slots\n0\n"), 2);
  try {
    parse("dropped,delay_slots\n0,1\nyes,1\n");
    FAIL() << "accepted a bad trace";
  } catch (const PacketTraceError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3: expected dropped 0 or 1, got 'yes'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ugv
