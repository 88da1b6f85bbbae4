// A writer of MCAP files (https://mcap.dev/spec, format version 0): the
// records this project needs, written in one pass.
//
//   <magic><Header><Schema>*<Channel>*(<Chunk><MessageIndex>*)*<DataEnd>
//   <Schema>*<Channel>*<Statistics><ChunkIndex>*<SummaryOffset>*<Footer><magic>
//
// Messages go into chunks of about Options::chunk_bytes (zstd-compressed
// unless Options::compression is empty), each
// followed by a Message Index per channel it holds and indexed in the
// summary; every chunk, the data section and the summary carry their CRC-32
// (zlib's, the one the spec names). Schemas and channels are written once,
// before the first chunk, and repeated in the summary. Debian packages no
// C++ MCAP library, hence this one; tests/foxglove/ reads its files with the
// official @mcap/core reader.
//
// A file is complete once finish() (or the destructor) has run; until then
// the chunks written so far are readable by a streaming reader. Not
// copyable; errors throw std::runtime_error naming the file.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

struct ZSTD_CCtx_s;  // zstd.h's ZSTD_CCtx

namespace ugv {

class McapWriter {
 public:
  struct Options {
    std::string profile;              ///< Header profile ("" = none)
    std::string library = "ugv_wncs_testbed";
    /// A chunk is closed once its records reach this size; > 0.
    std::size_t chunk_bytes = 1 << 20;
    /// "zstd" (level 3) or "" (none): the spec's names.
    std::string compression = "zstd";
  };

  McapWriter(const std::string& path, Options options);
  explicit McapWriter(const std::string& path) : McapWriter(path, Options{}) {}
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Both only before the first message. Return the new id (from 1).
  std::uint16_t addSchema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t addChannel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding);
  /// Appends a message; `log_time_ns` must not decrease on a channel.
  void write(std::uint16_t channel_id, std::uint64_t log_time_ns, const std::string& data);
  /// Closes the last chunk and writes the summary and footer; once.
  void finish();

  std::uint64_t messageCount() const { return message_count_; }
  std::uint64_t bytesWritten() const { return position_; }

 private:
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length, index_length, compressed_size, uncompressed_size;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };

  void put(const std::string& bytes);  ///< to the file, counted (and into the data CRC before DataEnd)
  void flushChunk();

  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::string path_;
  Options options_;
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::uint64_t position_ = 0;
  std::uint32_t data_crc_ = 0;
  bool in_data_ = true;
  bool finished_ = false;
  /// The Schema and Channel records, as written (and repeated in the summary).
  std::vector<std::string> schema_records_;
  std::vector<std::string> channel_records_;

  // The chunk being filled, and what compresses it (kept between chunks).
  std::string chunk_records_;
  struct ZstdFreer {
    void operator()(ZSTD_CCtx_s* context) const;
  };
  std::unique_ptr<ZSTD_CCtx_s, ZstdFreer> zstd_;
  std::string compressed_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;  ///< time, offset

  std::vector<ChunkIndex> chunks_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::map<std::uint16_t, std::uint32_t> sequences_;
  std::uint64_t message_count_ = 0;
  std::uint64_t first_time_ = 0, last_time_ = 0;
};

}  // namespace ugv
