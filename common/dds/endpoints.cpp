#include "common/dds/endpoints.hpp"

#include <algorithm>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>

namespace ugv {
namespace {

using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

eprosima::fastrtps::Duration_t toDuration(std::chrono::nanoseconds ns) {
  const auto count = ns.count();
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(count / 1'000'000'000),
                                        static_cast<std::uint32_t>(count % 1'000'000'000));
}

// Policies shared by writers and readers; see the header for why.
template <typename Qos>
void applyCommonQos(Qos& qos, Delivery delivery, std::int32_t max_samples) {
  if (max_samples <= 0) throw std::invalid_argument("DDS max_samples must be > 0");
  if (delivery == Delivery::kEverySample) {
    qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  } else {
    qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = max_samples;
  }
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  // Our topics are keyless: one instance, which gets the whole history.
  qos.resource_limits().max_samples = max_samples;
  qos.resource_limits().max_instances = 1;
  qos.resource_limits().max_samples_per_instance = max_samples;
  qos.resource_limits().allocated_samples = std::min(max_samples, 16);
  qos.data_sharing().off();
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
}

// Polls `count` (cheap: reads a cached status) until it reaches `wanted`.
template <typename CountFn>
MatchStatus waitForCount(CountFn count, int wanted, std::chrono::milliseconds timeout,
                         const std::string& what, const std::string& peers) {
  const auto deadline = Clock::now() + timeout;
  MatchStatus status;
  status.wanted = wanted;
  for (;;) {
    status.matched = count();
    if (status.matched >= wanted) {
      status.ok = true;
      return status;
    }
    if (Clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  status.missing = what + ": " + std::to_string(wanted - status.matched) + " of " +
                   std::to_string(wanted) + " " + peers + " missing after " +
                   std::to_string(timeout.count()) + " ms";
  return status;
}

std::string describe(const char* kind, const std::string& topic, const std::string& type,
                     int domain) {
  return std::string(kind) + " on '" + topic + "' [" + type + "] in domain " +
         std::to_string(domain);
}

}  // namespace

bool SenderId::sameParticipant(const SenderId& other) const {
  constexpr std::size_t kPrefixBytes = 12;  // RTPS GuidPrefix_t
  return std::equal(guid.begin(), guid.begin() + kPrefixBytes, other.guid.begin());
}

namespace {

// Fast DDS makes the instance handle of an endpoint from its GUID.
SenderId senderOf(const fdds::InstanceHandle_t& handle) {
  const eprosima::fastrtps::rtps::GUID_t guid = eprosima::fastrtps::rtps::iHandle2GUID(handle);
  SenderId id;
  std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value), id.guid.begin());
  std::copy(std::begin(guid.entityId.value), std::end(guid.entityId.value), id.guid.begin() + 12);
  return id;
}

}  // namespace

namespace detail {

// Listener of our writer's or reader's match events (Fast DDS threads).
class MatchedEndpoints : public fdds::DataWriterListener, public fdds::DataReaderListener {
 public:
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& status) override {
    update(status.last_subscription_handle, status.current_count_change);
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) override {
    update(status.last_publication_handle, status.current_count_change);
  }
  bool contains(const SenderId& participant) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return std::any_of(ids_.begin(), ids_.end(), [&](const SenderId& id) { return id.sameParticipant(participant); });
  }

 private:
  void update(const fdds::InstanceHandle_t& handle, int change) {
    const SenderId id = senderOf(handle);
    const std::lock_guard<std::mutex> lock(mutex_);
    if (change > 0) {
      ids_.push_back(id);
    } else if (change < 0) {
      ids_.erase(std::remove(ids_.begin(), ids_.end(), id), ids_.end());
    }
  }

  mutable std::mutex mutex_;
  std::vector<SenderId> ids_;
};

WriterBase::WriterBase(const DdsParticipant& participant, std::string topic_name,
                       fdds::TopicDataType* (*new_type)(), const WriterOptions& options)
    : participant_(participant.handle()),
      topic_name_(std::move(topic_name)),
      matched_(std::make_unique<MatchedEndpoints>()) {
  fdds::Topic* topic = participant_->topic(topic_name_, new_type);
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  applyCommonQos(qos, options.delivery, options.max_samples);
  qos.reliability().max_blocking_time = toDuration(options.max_blocking_time);
  qos.reliable_writer_qos().times.heartbeatPeriod = toDuration(options.heartbeat_period);
  // Resend as soon as a reader asks (Fast DDS waits 5 ms by default).
  qos.reliable_writer_qos().times.nackResponseDelay = toDuration(std::chrono::milliseconds(0));
  publisher_ = participant_->get()->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  if (publisher_ != nullptr) {
    writer_ = publisher_->create_datawriter(topic, qos, matched_.get(), fdds::StatusMask::publication_matched());
  }
  if (writer_ == nullptr) {
    if (publisher_ != nullptr) participant_->get()->delete_publisher(publisher_);
    throw std::runtime_error("cannot create DDS writer on '" + topic_name_ + "'");
  }
}

WriterBase::~WriterBase() {
  publisher_->delete_datawriter(writer_);
  participant_->get()->delete_publisher(publisher_);
}

bool WriterBase::writeSample(const void* sample) {
  // Fast DDS takes a non-const pointer but only reads (serializes) the sample.
  return writer_->write(const_cast<void*>(sample));
}

int WriterBase::matchedReaders() const {
  fdds::PublicationMatchedStatus status;
  writer_->get_publication_matched_status(status);
  return status.current_count;
}

bool WriterBase::matchedWith(const SenderId& participant) const { return matched_->contains(participant); }

MatchStatus WriterBase::waitForMatched(int readers, std::chrono::milliseconds timeout) const {
  return waitForCount([this] { return matchedReaders(); }, readers, timeout,
                      describe("writer", topic_name_, writer_->get_topic()->get_type_name(),
                               participant_->domainId()),
                      "readers");
}

bool WriterBase::waitForAcknowledgments(std::chrono::milliseconds timeout) const {
  return writer_->wait_for_acknowledgments(toDuration(timeout)) == ReturnCode::RETCODE_OK;
}

ReaderBase::ReaderBase(const DdsParticipant& participant, std::string topic_name,
                       fdds::TopicDataType* (*new_type)(), const ReaderOptions& options)
    : participant_(participant.handle()),
      topic_name_(std::move(topic_name)),
      matched_(std::make_unique<MatchedEndpoints>()) {
  fdds::Topic* topic = participant_->topic(topic_name_, new_type);
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  applyCommonQos(qos, options.delivery, options.max_samples);
  // Ask for a missing sample as soon as a heartbeat shows it (default: 5 ms later).
  qos.reliable_reader_qos().times.heartbeatResponseDelay = toDuration(std::chrono::milliseconds(0));
  subscriber_ = participant_->get()->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (subscriber_ != nullptr) {
    reader_ = subscriber_->create_datareader(topic, qos, matched_.get(), fdds::StatusMask::subscription_matched());
  }
  if (reader_ == nullptr) {
    if (subscriber_ != nullptr) participant_->get()->delete_subscriber(subscriber_);
    throw std::runtime_error("cannot create DDS reader on '" + topic_name_ + "'");
  }
}

ReaderBase::~ReaderBase() {
  subscriber_->delete_datareader(reader_);
  participant_->get()->delete_subscriber(subscriber_);
}

bool ReaderBase::takeSample(void* sample, SenderId* sender, std::int64_t* received_ns) {
  fdds::SampleInfo info;
  while (reader_->take_next_sample(sample, &info) == ReturnCode::RETCODE_OK) {
    if (!info.valid_data) continue;  // a lifecycle notice: skip it
    if (sender != nullptr) *sender = senderOf(info.publication_handle);
    if (received_ns != nullptr) *received_ns = info.reception_timestamp.to_ns();
    return true;
  }
  return false;
}

int ReaderBase::matchedWriters() const {
  fdds::SubscriptionMatchedStatus status;
  reader_->get_subscription_matched_status(status);
  return status.current_count;
}

bool ReaderBase::matchedWith(const SenderId& participant) const { return matched_->contains(participant); }

MatchStatus ReaderBase::waitForMatched(int writers, std::chrono::milliseconds timeout) const {
  return waitForCount([this] { return matchedWriters(); }, writers, timeout,
                      describe("reader", topic_name_,
                               reader_->get_topicdescription()->get_type_name(),
                               participant_->domainId()),
                      "writers");
}

bool ReaderBase::waitForData(std::chrono::nanoseconds timeout) const {
  return reader_->wait_for_unread_message(toDuration(timeout));
}

}  // namespace detail
}  // namespace ugv
