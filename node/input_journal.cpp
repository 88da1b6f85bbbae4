#include "node/input_journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "common/file_text.hpp"
#include "common/random_streams.hpp"
#include "node/incarnation.hpp"

namespace ugv {

namespace {

template <typename Int>
void put(std::string& out, Int value) {
  for (std::size_t i = 0; i < sizeof(Int); ++i) out.push_back(static_cast<char>((static_cast<std::uint64_t>(value) >> (8 * i)) & 0xFF));
}

/// Reads an Int at `at` (advancing it); false if the text ends first.
template <typename Int>
bool get(const std::string& in, std::size_t& at, Int& value) {
  if (in.size() - at < sizeof(Int)) return false;
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < sizeof(Int); ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(in[at + i])) << (8 * i);
  value = static_cast<Int>(v);
  at += sizeof(Int);
  return true;
}

}  // namespace

std::map<Slot, JournalRecord> InputJournal::readFile(const std::string& path) {
  const std::string text = readFileText(path).value_or("");
  std::map<Slot, JournalRecord> records;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t begin = at;
    std::int64_t slot = 0;
    std::uint8_t has_packet = 0;
    std::uint32_t length = 0;
    if (!get(text, at, slot) || !get(text, at, has_packet) || !get(text, at, length) || text.size() - at < length) break;
    std::string bytes = text.substr(at, length);
    at += length;
    std::uint64_t checksum = 0;
    if (!get(text, at, checksum) || checksum != hashPurpose(std::string_view(text).substr(begin, at - 8 - begin))) break;
    records.emplace(slot, has_packet != 0 ? JournalRecord(std::move(bytes)) : std::nullopt);
  }
  return records;
}

InputJournal::InputJournal(const std::string& directory, const std::string& name, int incarnation)
    : path_(directory + "/" + incarnationFile(name, incarnation)) {
  for (const IncarnationFile& file : incarnationsOf(directory, name)) {
    if (file.incarnation >= incarnation) continue;
    for (auto& [slot, record] : readFile(file.path)) earlier_.emplace(slot, std::move(record));
  }
  while (earlier_.count(recorded_end_) != 0) ++recorded_end_;
  fd_ = ::open(path_.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot create " + path_ + ": " + std::strerror(errno));
}

InputJournal::~InputJournal() {
  if (fd_ >= 0) ::close(fd_);
}

const JournalRecord* InputJournal::recorded(Slot k) const {
  if (k >= recorded_end_) return nullptr;
  return &earlier_.at(k);
}

void InputJournal::append(Slot k, const JournalRecord& record) {
  std::string out;
  put<std::int64_t>(out, k);
  put<std::uint8_t>(out, record ? 1 : 0);
  put<std::uint32_t>(out, static_cast<std::uint32_t>(record ? record->size() : 0));
  if (record) out += *record;
  put<std::uint64_t>(out, hashPurpose(out));
  const ssize_t written = ::write(fd_, out.data(), out.size());
  if (written != static_cast<ssize_t>(out.size())) {
    throw std::runtime_error("cannot append to " + path_ + ": " +
                             (written < 0 ? std::strerror(errno) : std::string("short write")));
  }
}

}  // namespace ugv
