#include "common/dds/participant.hpp"

#include <algorithm>

#include <fstream>
#include <iterator>
#include <regex>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "common/dds/endpoints.hpp"

namespace ugv {
namespace {

using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
constexpr int kMaxDomainId = 232;

fdds::DomainParticipant* createParticipant(const ParticipantOptions& options) {
  const std::string where =
      "profile '" + options.profile_name + "' of '" + options.profile_file + "'";
  if (options.domain_id < 0 || options.domain_id > kMaxDomainId) {
    throw std::runtime_error("DDS domain id " + std::to_string(options.domain_id) +
                             " is outside 0.." + std::to_string(kMaxDomainId));
  }
  std::ifstream file(options.profile_file);
  if (!file) {
    throw std::runtime_error("DDS profiles file '" + options.profile_file +
                             "' cannot be read");
  }
  // Refuse a template (multihost.xml) whose placeholders were not filled in:
  // Fast DDS would take "@HOST_IP@" for a host name and query DNS for it.
  const std::string text{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  std::smatch placeholder;
  if (std::regex_search(text, placeholder, std::regex("@[A-Z0-9_]+@"))) {
    throw std::runtime_error("DDS profiles file '" + options.profile_file +
                             "' still has the template placeholder " + placeholder.str());
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Loading the same file again (a second participant in this process) is a
  // no-op for Fast DDS and returns OK.
  if (factory->load_XML_profiles_file(options.profile_file) != ReturnCode::RETCODE_OK) {
    throw std::runtime_error("DDS profiles file '" + options.profile_file +
                             "' is not valid Fast DDS XML (see the log above)");
  }
  fdds::DomainParticipantQos probe;
  if (factory->get_participant_qos_from_profile(options.profile_name, probe) !=
      ReturnCode::RETCODE_OK) {
    throw std::runtime_error("no participant " + where);
  }
  fdds::DomainParticipant* participant = factory->create_participant_with_profile(
      static_cast<fdds::DomainId_t>(options.domain_id), options.profile_name);
  if (participant == nullptr) {
    throw std::runtime_error("cannot create a DDS participant from " + where +
                             " in domain " + std::to_string(options.domain_id));
  }
  return participant;
}

}  // namespace

namespace detail {

ParticipantHandle::ParticipantHandle(fdds::DomainParticipant* participant, int domain_id)
    : participant_(participant), domain_id_(domain_id) {}

ParticipantHandle::~ParticipantHandle() {
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* ParticipantHandle::topic(const std::string& name,
                                      fdds::TopicDataType* (*new_type)()) {
  fdds::TypeSupport type(new_type());
  const std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name()) {
      throw std::runtime_error("DDS topic '" + name + "' already carries " +
                               it->second->get_type_name() + ", not " +
                               type.get_type_name());
    }
    return it->second;
  }
  if (participant_->find_type(type.get_type_name()).empty() &&
      type.register_type(participant_) != ReturnCode::RETCODE_OK) {
    throw std::runtime_error("cannot register DDS type " + type.get_type_name());
  }
  fdds::Topic* topic =
      participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw std::runtime_error("cannot create DDS topic '" + name + "'");
  }
  topics_.emplace(name, topic);
  return topic;
}

}  // namespace detail

DdsParticipant::DdsParticipant(const ParticipantOptions& options)
    : options_(options),
      handle_(std::make_shared<detail::ParticipantHandle>(createParticipant(options),
                                                          options.domain_id)) {}

SenderId DdsParticipant::id() const {
  const auto& guid = handle_->get()->guid();
  SenderId id;
  std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value), id.guid.begin());
  std::copy(std::begin(guid.entityId.value), std::end(guid.entityId.value), id.guid.begin() + 12);
  return id;
}

}  // namespace ugv
