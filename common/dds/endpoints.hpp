// Typed DDS endpoints: Writer<T> and Reader<T> for the packets of
// idl/ugv_packets.idl (any T with a TopicTraits<T>, see topics.hpp).
//
// QoS, fixed here rather than in XML: VOLATILE, no data sharing (so every
// byte goes through the profile's transports, and nothing is put in
// /dev/shm), dynamically sized sample memory (the bounded IDL sequences would
// otherwise preallocate their maximum size per sample), and the Delivery of
// the options: RELIABLE + KEEP_ALL (the default) means nothing is dropped
// between matched endpoints: a writer whose reader does not keep up blocks in
// write() for at most `max_blocking_time`, then write() fails.
// BEST_EFFORT + KEEP_LAST means a lost sample stays lost and holds up none of
// the later ones. Both ends of a topic must use the same Delivery (a reliable
// reader does not match a best-effort writer). VOLATILE means a reader only
// gets samples written after it matched: wait for matching before the run
// starts.
//
// Endpoints are neither copyable nor movable (hold them by value or in a
// unique_ptr). Calls on one endpoint from several threads are safe.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/dds/participant.hpp"

namespace eprosima::fastdds::dds {
class Publisher;
class DataWriter;
class Subscriber;
class DataReader;
}  // namespace eprosima::fastdds::dds

namespace ugv {

/// How the samples of a topic travel.
enum class Delivery {
  /// RELIABLE, KEEP_ALL: every sample reaches every matched reader, in order;
  /// a lost one is repaired, and every later sample waits for the repair.
  /// For data where each sample counts (lock-step's ring, peer status).
  kEverySample,
  /// BEST_EFFORT, KEEP_LAST: a sample lost on the network is lost, and the
  /// later ones are not held up. For real-time per-slot data, which is
  /// worthless once its slot has passed.
  kLatestOnly,
};

struct WriterOptions {
  /// Longest a write() blocks while the history is full of samples not yet
  /// acknowledged by every matched reader. Default: 1 s.
  std::chrono::milliseconds max_blocking_time{1000};
  /// History capacity: unacknowledged samples kept for retransmission
  /// (kLatestOnly: samples kept, none retransmitted). Default: 1000.
  std::int32_t max_samples = 1000;
  /// Heartbeat period, sent only while samples are unacknowledged; bounds
  /// the time to repair a lost sample: in lock-step the ring waits for it,
  /// so every frame lost costs about one period (the Fast DDS default is
  /// 3 s). With 5 ms (and no NACK or heartbeat response delay, see
  /// endpoints.cpp) 5 % frame loss between hosts costs the lock-step circle
  /// about 1.4x its clean wall time; with 100 ms it cost 13x
  /// (docs/distributed.md, "Lossy links"). Default: 5 ms.
  std::chrono::milliseconds heartbeat_period{5};
  /// Default: kEverySample.
  Delivery delivery = Delivery::kEverySample;
};

struct ReaderOptions {
  /// History capacity: received samples not yet taken. When it is full the
  /// reader stops acknowledging and the writer blocks (kLatestOnly: the
  /// oldest untaken sample is dropped). Default: 1000.
  std::int32_t max_samples = 1000;
  /// Default: kEverySample; must be the writers' Delivery.
  Delivery delivery = Delivery::kEverySample;
};

/// Outcome of waiting for matches. `missing` is empty when ok, otherwise a
/// sentence naming the endpoint, topic, domain and how many peers are absent.
struct MatchStatus {
  bool ok = false;
  int matched = 0;
  int wanted = 0;
  std::string missing;
  explicit operator bool() const { return ok; }
};

/// Who wrote a sample: the DDS writer's GUID, whose first 12 bytes (the GUID
/// prefix) identify its participant, i.e. the sending process. Lets a
/// receiver tell the packets of its expected peer from those of anyone else
/// on the same topic. A plain value.
struct SenderId {
  std::array<std::uint8_t, 16> guid{};

  /// True when both writers belong to the same participant.
  bool sameParticipant(const SenderId& other) const;
  bool operator==(const SenderId& other) const { return guid == other.guid; }
  bool operator!=(const SenderId& other) const { return guid != other.guid; }
};

/// A received sample, its writer and when it reached this process.
template <typename T>
struct Received {
  T sample;
  SenderId sender;
  /// System-clock ns at which Fast DDS received it (its reception time
  /// stamp, taken in its receive thread): the arrival time, however long
  /// the sample then waited to be taken.
  std::int64_t received_ns = 0;
};

namespace detail {

/// Keeps the GUIDs of the remote endpoints matched with one of ours.
class MatchedEndpoints;

/// Untyped part of Writer<T>; see Writer for the public API.
class WriterBase {
 public:
  WriterBase(const WriterBase&) = delete;
  WriterBase& operator=(const WriterBase&) = delete;

  const std::string& topicName() const { return topic_name_; }
  /// Number of readers currently matched.
  int matchedReaders() const;
  /// True when a reader of `participant`'s participant is matched (see
  /// SenderId::sameParticipant), e.g. the peer this writer is meant for.
  bool matchedWith(const SenderId& participant) const;
  /// Waits until at least `readers` readers are matched, or `timeout`.
  MatchStatus waitForMatched(int readers, std::chrono::milliseconds timeout) const;
  /// Waits until every matched reader acknowledged every sample written so
  /// far; false on timeout. Use before tearing down so nothing is lost.
  bool waitForAcknowledgments(std::chrono::milliseconds timeout) const;
  /// Writes the last sample written once more, e.g. for a reader that
  /// matched after it was sent (a restarted process: VOLATILE readers get
  /// nothing older than themselves). False if there is none or it could
  /// not be queued.
  virtual bool rewriteLast() = 0;

 protected:
  WriterBase(const DdsParticipant& participant, std::string topic_name,
             fdds::TopicDataType* (*new_type)(), const WriterOptions& options);
  virtual ~WriterBase();
  bool writeSample(const void* sample);

 private:
  std::shared_ptr<detail::ParticipantHandle> participant_;
  std::string topic_name_;
  std::unique_ptr<MatchedEndpoints> matched_;
  fdds::Publisher* publisher_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
};

/// Untyped part of Reader<T>; see Reader for the public API.
class ReaderBase {
 public:
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;

  const std::string& topicName() const { return topic_name_; }
  /// Number of writers currently matched.
  int matchedWriters() const;
  /// True when a writer of `participant`'s participant is matched.
  bool matchedWith(const SenderId& participant) const;
  /// Waits until at least `writers` writers are matched, or `timeout`.
  MatchStatus waitForMatched(int writers, std::chrono::milliseconds timeout) const;
  /// Waits until a sample not yet taken is available; false on timeout.
  bool waitForData(std::chrono::nanoseconds timeout) const;

 protected:
  ReaderBase(const DdsParticipant& participant, std::string topic_name,
             fdds::TopicDataType* (*new_type)(), const ReaderOptions& options);
  ~ReaderBase();
  /// Takes the next sample with valid data into `sample`, its writer into
  /// `sender` and its reception time into `received_ns` (each if not null);
  /// false if none.
  bool takeSample(void* sample, SenderId* sender = nullptr, std::int64_t* received_ns = nullptr);

 private:
  std::shared_ptr<detail::ParticipantHandle> participant_;
  std::string topic_name_;
  std::unique_ptr<MatchedEndpoints> matched_;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
};

}  // namespace detail

/// Publishes packets of type T on one topic.
template <typename T>
class Writer : public detail::WriterBase {
 public:
  /// Writer on TopicTraits<T>::kDefaultTopic.
  explicit Writer(const DdsParticipant& participant, const WriterOptions& options = {})
      : Writer(participant, TopicTraits<T>::kDefaultTopic, options) {}

  Writer(const DdsParticipant& participant, std::string topic_name,
         const WriterOptions& options = {})
      : WriterBase(participant, std::move(topic_name), &TopicTraits<T>::newType, options) {}

  /// Sends one sample. False if it could not be queued: the history stayed
  /// full for max_blocking_time. Fast DDS 2.9 does not enforce the IDL
  /// sequence bounds (with dynamic sample memory a longer sequence is sent
  /// as is); build samples with the converters, which do.
  bool write(const T& sample) {
    {
      const std::lock_guard<std::mutex> lock(last_mutex_);
      last_ = sample;
    }
    return writeSample(&sample);
  }

  bool rewriteLast() override {
    std::optional<T> last;
    {
      const std::lock_guard<std::mutex> lock(last_mutex_);
      last = last_;
    }
    return last && writeSample(&*last);
  }

  /// write(), throwing std::runtime_error("could not publish <what>") if the
  /// sample could not be queued: a slot loop cannot go on without its packet.
  void writeOrThrow(const T& sample, const std::string& what) {
    if (!write(sample)) throw std::runtime_error("could not publish " + what);
  }

 private:
  std::mutex last_mutex_;
  std::optional<T> last_;
};

/// Receives packets of type T from one topic, in the order each writer sent
/// them.
template <typename T>
class Reader : public detail::ReaderBase {
 public:
  /// Reader on TopicTraits<T>::kDefaultTopic.
  explicit Reader(const DdsParticipant& participant, const ReaderOptions& options = {})
      : Reader(participant, TopicTraits<T>::kDefaultTopic, options) {}

  Reader(const DdsParticipant& participant, std::string topic_name,
         const ReaderOptions& options = {})
      : ReaderBase(participant, std::move(topic_name), &TopicTraits<T>::newType, options) {}

  /// Removes and returns every sample received so far; empty if none.
  /// Never blocks.
  std::vector<T> takeAll() {
    std::vector<T> samples;
    for (T sample; takeSample(&sample); sample = T()) samples.push_back(std::move(sample));
    return samples;
  }

  /// As takeAll(), with the writer of each sample.
  std::vector<Received<T>> takeAllWithSenders() {
    std::vector<Received<T>> samples;
    for (Received<T> r; takeSample(&r.sample, &r.sender, &r.received_ns); r = Received<T>()) {
      samples.push_back(std::move(r));
    }
    return samples;
  }
};

}  // namespace ugv
