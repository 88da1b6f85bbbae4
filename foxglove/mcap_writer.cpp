#include "foxglove/mcap_writer.hpp"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace ugv {
namespace {

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

const std::string kMagic("\x89MCAP0\r\n", 8);

// Little-endian fields, as the spec's serialization section defines them.
template <typename T>
void le(std::string& out, T value) {
  for (std::size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<char>((static_cast<std::uint64_t>(value) >> (8 * i)) & 0xff));
}
void u8(std::string& out, std::uint8_t v) { le(out, v); }
void u16(std::string& out, std::uint16_t v) { le(out, v); }
void u32(std::string& out, std::uint32_t v) { le(out, v); }
void u64(std::string& out, std::uint64_t v) { le(out, v); }
/// String and Bytes with a uint32 length prefix.
void prefixed(std::string& out, const std::string& bytes) {
  u32(out, static_cast<std::uint32_t>(bytes.size()));
  out += bytes;
}
std::string record(Opcode op, const std::string& content) {
  std::string out;
  u8(out, op);
  u64(out, content.size());
  return out + content;
}
std::uint32_t crc32Of(std::uint32_t crc, const std::string& bytes) {
  return static_cast<std::uint32_t>(
      ::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

}  // namespace

McapWriter::McapWriter(const std::string& path, Options options) : path_(path), options_(std::move(options)) {
  if (options_.chunk_bytes == 0) throw std::invalid_argument("McapWriter: chunk_bytes must be > 0");
  if (!options_.compression.empty() && options_.compression != "zstd") {
    throw std::invalid_argument("McapWriter: compression must be \"zstd\" or empty, got " + options_.compression);
  }
  file_.reset(std::fopen(path.c_str(), "wb"));
  if (!file_) throw std::runtime_error("cannot open " + path + " for writing");
  data_crc_ = crc32Of(0, "");
  put(kMagic);
  std::string header;
  prefixed(header, options_.profile);
  prefixed(header, options_.library);
  put(record(kHeader, header));
}

McapWriter::~McapWriter() {
  try {
    finish();
  } catch (const std::exception&) {
    // A destructor must not throw; finish() called explicitly reports it.
  }
}

void McapWriter::ZstdFreer::operator()(ZSTD_CCtx_s* context) const { ZSTD_freeCCtx(context); }

void McapWriter::put(const std::string& bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_.get()) != bytes.size()) {
    throw std::runtime_error("cannot write " + path_);
  }
  if (in_data_) data_crc_ = crc32Of(data_crc_, bytes);
  position_ += bytes.size();
}

std::uint16_t McapWriter::addSchema(const std::string& name, const std::string& encoding, const std::string& data) {
  if (message_count_ > 0 || finished_) throw std::logic_error("McapWriter: schemas come before the first message");
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  std::string content;
  u16(content, id);
  prefixed(content, name);
  prefixed(content, encoding);
  prefixed(content, data);
  schema_records_.push_back(record(kSchema, content));
  put(schema_records_.back());
  return id;
}

std::uint16_t McapWriter::addChannel(std::uint16_t schema_id, const std::string& topic,
                                     const std::string& message_encoding) {
  if (message_count_ > 0 || finished_) throw std::logic_error("McapWriter: channels come before the first message");
  if (schema_id == 0 || schema_id > schema_records_.size()) throw std::invalid_argument("McapWriter: unknown schema id");
  const auto id = static_cast<std::uint16_t>(channel_records_.size() + 1);
  std::string content;
  u16(content, id);
  u16(content, schema_id);
  prefixed(content, topic);
  prefixed(content, message_encoding);
  u32(content, 0);  // metadata: an empty map
  channel_records_.push_back(record(kChannel, content));
  put(channel_records_.back());
  return id;
}

void McapWriter::write(std::uint16_t channel_id, std::uint64_t log_time_ns, const std::string& data) {
  if (finished_) throw std::logic_error("McapWriter: write after finish");
  if (channel_id == 0 || channel_id > channel_records_.size()) throw std::invalid_argument("McapWriter: unknown channel id");
  std::string content;
  u16(content, channel_id);
  u32(content, sequences_[channel_id]++);
  u64(content, log_time_ns);
  u64(content, log_time_ns);  // publish time: the same slot time
  content += data;
  if (chunk_records_.empty()) chunk_start_ = chunk_end_ = log_time_ns;
  chunk_start_ = std::min(chunk_start_, log_time_ns);
  chunk_end_ = std::max(chunk_end_, log_time_ns);
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_records_.size());
  chunk_records_ += record(kMessage, content);
  if (message_count_ == 0) first_time_ = last_time_ = log_time_ns;
  first_time_ = std::min(first_time_, log_time_ns);
  last_time_ = std::max(last_time_, log_time_ns);
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_records_.size() >= options_.chunk_bytes) flushChunk();
}

void McapWriter::flushChunk() {
  if (chunk_records_.empty()) return;
  // The compressed bytes go into a buffer kept from chunk to chunk, by a
  // kept zstd context, and the record goes to the file in pieces: a fresh
  // megabyte-sized buffer (and a fresh context's workspace) for every chunk
  // faulted its pages in each time, 44,000 page faults and 0.35 s of a
  // guided 50 s circle, depending on where the allocator put them.
  if (options_.compression == "zstd") {
    if (!zstd_) zstd_.reset(ZSTD_createCCtx());
    if (!zstd_) throw std::runtime_error("zstd: cannot create a compression context");
    compressed_.resize(ZSTD_compressBound(chunk_records_.size()));
    const std::size_t size = ZSTD_compressCCtx(zstd_.get(), compressed_.data(), compressed_.size(),
                                               chunk_records_.data(), chunk_records_.size(), 3);
    if (ZSTD_isError(size)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(size));
    compressed_.resize(size);
  }
  const std::string& stored = options_.compression == "zstd" ? compressed_ : chunk_records_;
  std::string fields;
  u64(fields, chunk_start_);
  u64(fields, chunk_end_);
  u64(fields, chunk_records_.size());
  u32(fields, crc32Of(crc32Of(0, ""), chunk_records_));  // of the uncompressed records
  prefixed(fields, options_.compression);
  u64(fields, stored.size());
  std::string opening;
  u8(opening, kChunk);
  u64(opening, fields.size() + stored.size());
  ChunkIndex index{chunk_start_, chunk_end_, position_, 0, 0, stored.size(), chunk_records_.size(), {}};
  put(opening);
  put(fields);
  put(stored);
  index.length = opening.size() + fields.size() + stored.size();
  for (const auto& [channel, entries] : chunk_index_) {
    std::string body;
    u16(body, channel);
    u32(body, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time, offset] : entries) {
      u64(body, time);
      u64(body, offset);
    }
    index.index_offsets[channel] = position_;
    const std::string message_index = record(kMessageIndex, body);
    put(message_index);
    index.index_length += message_index.size();
  }
  chunks_.push_back(std::move(index));
  chunk_records_.clear();
  chunk_index_.clear();
}

void McapWriter::finish() {
  if (finished_) return;
  finished_ = true;
  flushChunk();
  std::string data_end;
  u32(data_end, data_crc_);
  put(record(kDataEnd, data_end));
  in_data_ = false;

  // The summary: schemas, channels, statistics, chunk indexes, each group
  // located by a Summary Offset record.
  const std::uint64_t summary_start = position_;
  std::string summary, offsets;
  const auto group = [&](Opcode op, const std::string& records) {
    if (records.empty()) return;
    u8(offsets, kSummaryOffset);
    u64(offsets, 17);
    u8(offsets, op);
    u64(offsets, summary_start + summary.size());
    u64(offsets, records.size());
    summary += records;
  };
  std::string schemas, channels, chunk_indexes;
  for (const std::string& r : schema_records_) schemas += r;
  for (const std::string& r : channel_records_) channels += r;
  std::string statistics;
  u64(statistics, message_count_);
  u16(statistics, static_cast<std::uint16_t>(schema_records_.size()));
  u32(statistics, static_cast<std::uint32_t>(channel_records_.size()));
  u32(statistics, 0);  // attachments
  u32(statistics, 0);  // metadata
  u32(statistics, static_cast<std::uint32_t>(chunks_.size()));
  u64(statistics, first_time_);
  u64(statistics, last_time_);
  u32(statistics, static_cast<std::uint32_t>(channel_counts_.size() * 10));
  for (const auto& [channel, count] : channel_counts_) {
    u16(statistics, channel);
    u64(statistics, count);
  }
  for (const ChunkIndex& c : chunks_) {
    std::string content;
    u64(content, c.start_time);
    u64(content, c.end_time);
    u64(content, c.offset);
    u64(content, c.length);
    u32(content, static_cast<std::uint32_t>(c.index_offsets.size() * 10));
    for (const auto& [channel, offset] : c.index_offsets) {
      u16(content, channel);
      u64(content, offset);
    }
    u64(content, c.index_length);
    prefixed(content, options_.compression);
    u64(content, c.compressed_size);
    u64(content, c.uncompressed_size);
    chunk_indexes += record(kChunkIndex, content);
  }
  group(kSchema, schemas);
  group(kChannel, channels);
  group(kStatistics, record(kStatistics, statistics));
  group(kChunkIndex, chunk_indexes);

  std::string footer;
  u8(footer, kFooter);
  u64(footer, 20);
  u64(footer, summary_start);
  u64(footer, summary_start + summary.size());
  const std::uint32_t summary_crc = crc32Of(crc32Of(crc32Of(crc32Of(0, ""), summary), offsets), footer);
  u32(footer, summary_crc);
  put(summary + offsets + footer + kMagic);
  if (std::fflush(file_.get()) != 0) throw std::runtime_error("cannot write " + path_);
}

}  // namespace ugv
