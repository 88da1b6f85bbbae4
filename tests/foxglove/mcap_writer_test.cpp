// The MCAP writer's layout, decoded by hand from the spec's record tables
// (tests/foxglove/check_mcap.js reads whole runs with the official reader):
// magic at both ends, the header, the data section's CRC in DataEnd, a
// chunk's CRC over its uncompressed records (zstd or stored), the footer
// pointing at the summary and its CRC.
#include "foxglove/mcap_writer.hpp"

#include <gtest/gtest.h>
#include <zlib.h>
#include <zstd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

namespace ugv {
namespace {

const std::string kMagic("\x89MCAP0\r\n", 8);

std::uint64_t le(const std::string& b, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
  return v;
}
std::uint32_t crc(const std::string& b, std::size_t from, std::size_t to) {
  return static_cast<std::uint32_t>(::crc32(::crc32(0, nullptr, 0), reinterpret_cast<const Bytef*>(b.data() + from),
                                            static_cast<uInt>(to - from)));
}
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string writeTwoMessages(const std::string& compression) {
  const std::string path = ::testing::TempDir() + "/two_messages_" + compression + ".mcap";
  McapWriter::Options options;
  options.compression = compression;
  McapWriter writer(path, options);
  const std::uint16_t schema = writer.addSchema("ugv.Test", "jsonschema", "{}");
  const std::uint16_t channel = writer.addChannel(schema, "/test", "json");
  EXPECT_EQ(schema, 1);
  EXPECT_EQ(channel, 1);
  writer.write(channel, 10, "{\"a\":1}");
  writer.write(channel, 20, "{\"a\":2}");
  EXPECT_THROW(writer.addChannel(schema, "/late", "json"), std::logic_error);
  EXPECT_THROW(writer.write(2, 30, "{}"), std::invalid_argument);
  writer.finish();
  EXPECT_EQ(writer.messageCount(), 2u);
  return slurp(path);
}

/// Offset of the chunk record: after magic, header, schema and channel.
std::size_t chunkAt(const std::string& b) {
  std::size_t at = 8;
  for (int record = 0; record < 3; ++record) at += 9 + le(b, at + 1, 8);
  return at;
}

TEST(McapWriter, FramesTheFileAndChecksumsItsSections) {
  const std::string b = writeTwoMessages("");
  ASSERT_GT(b.size(), 100u);
  EXPECT_EQ(b.substr(0, 8), kMagic);
  EXPECT_EQ(b.substr(b.size() - 8), kMagic);
  // Header: profile "" (4 bytes), library "ugv_wncs_testbed" (4 + 16).
  EXPECT_EQ(b[8], 0x01);
  EXPECT_EQ(le(b, 9, 8), 4u + 4u + 16u);
  EXPECT_EQ(b.substr(8 + 9 + 8, 16), "ugv_wncs_testbed");

  const std::size_t footer = b.size() - 8 - 29;  // opcode, length, 8 + 8 + 4
  ASSERT_EQ(b[footer], 0x02);
  EXPECT_EQ(le(b, footer + 1, 8), 20u);
  const std::size_t summary = le(b, footer + 9, 8);
  const std::size_t offsets = le(b, footer + 17, 8);
  EXPECT_EQ(b[summary], 0x03);  // the schema, repeated
  EXPECT_EQ(b[offsets], 0x0E);  // summary offsets
  EXPECT_EQ(le(b, footer + 25, 4), crc(b, summary, footer + 25));

  const std::size_t data_end = summary - 13;
  ASSERT_EQ(b[data_end], 0x0F);
  EXPECT_EQ(le(b, data_end + 9, 4), crc(b, 0, data_end));

  const std::size_t chunk = chunkAt(b);
  ASSERT_EQ(b[chunk], 0x06);
  EXPECT_EQ(le(b, chunk + 9, 8), 10u);   // first log time
  EXPECT_EQ(le(b, chunk + 17, 8), 20u);  // last
  const std::size_t size = le(b, chunk + 25, 8);
  EXPECT_EQ(le(b, chunk + 37, 4), 0u);  // compression ""
  EXPECT_EQ(le(b, chunk + 41, 8), size);
  EXPECT_EQ(le(b, chunk + 33, 4), crc(b, chunk + 49, chunk + 49 + size));
  // Two messages: 9 + 2 + 4 + 8 + 8 + 7 bytes each; the second's sequence is 1.
  EXPECT_EQ(size, 2u * 38u);
  EXPECT_EQ(b[chunk + 49], 0x05);
  EXPECT_EQ(le(b, chunk + 49 + 38 + 9 + 2, 4), 1u);
  EXPECT_EQ(b.substr(chunk + 49 + 38 + 31, 7), "{\"a\":2}");
  // Its message index follows: channel 1, two (time, offset) pairs.
  const std::size_t index = chunk + 49 + size;
  ASSERT_EQ(b[index], 0x07);
  EXPECT_EQ(le(b, index + 9, 2), 1u);
  EXPECT_EQ(le(b, index + 11, 4), 32u);
  EXPECT_EQ(le(b, index + 15 + 16, 8), 20u);
  EXPECT_EQ(le(b, index + 15 + 24, 8), 38u);
}

TEST(McapWriter, CompressesChunksWithZstdAndChecksumsTheRecordsBeforeCompression) {
  const std::string stored = writeTwoMessages("");
  const std::string b = writeTwoMessages("zstd");
  const std::size_t chunk = chunkAt(b);
  ASSERT_EQ(b[chunk], 0x06);
  EXPECT_EQ(b.substr(chunk + 41, 4), "zstd");
  const std::size_t size = le(b, chunk + 25, 8);
  const std::size_t compressed = le(b, chunk + 45, 8);
  std::string records(size, '\0');
  ASSERT_EQ(ZSTD_decompress(records.data(), size, b.data() + chunk + 53, compressed), size);
  const std::size_t plain = chunkAt(stored);
  EXPECT_EQ(records, stored.substr(plain + 49, size));  // the same records
  EXPECT_EQ(le(b, chunk + 33, 4), le(stored, plain + 33, 4));  // and the same CRC
}

TEST(McapWriter, RefusesAnUnknownCompressionAndAnUnwritableFile) {
  McapWriter::Options lz4;
  lz4.compression = "lz4";
  EXPECT_THROW(McapWriter(::testing::TempDir() + "/x.mcap", lz4), std::invalid_argument);
  EXPECT_THROW(McapWriter("/nonexistent-folder/run.mcap"), std::runtime_error);
}

}  // namespace
}  // namespace ugv
