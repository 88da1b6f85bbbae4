#include "common/dds/participant.hpp"

#include <algorithm>

#include <spdlog/spdlog.h>

#include <regex>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "common/file_text.hpp"
#include "common/dds/endpoints.hpp"

namespace ugv {
namespace {

using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
constexpr int kMaxDomainId = 232;

/// The builtin DDS-Security plugins with `files` (Fast DDS property names).
void addSecurityProperties(fdds::DomainParticipantQos& qos, const SecurityFiles& files) {
  const auto uri = [](const std::string& path) { return "file://" + path; };
  const std::pair<std::string, std::string> properties[] = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", uri(files.identity_ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(files.certificate)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", uri(files.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(files.permissions_ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance", uri(files.governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", uri(files.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
  for (const auto& [name, value] : properties) qos.properties().properties().emplace_back(name, value);
}

}  // namespace

namespace detail {

struct ParticipantHandle::AuthenticationWatch : fdds::DomainParticipantListener {
  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::UNAUTHORIZED_PARTICIPANT) return;
    if (failures++ == 0) {
      spdlog::warn("a participant failed DDS-Security authentication and is ignored (counted in "
                   "failed_authentications)");
    }
  }
  std::atomic<long> failures{0};
};

}  // namespace detail

namespace {

fdds::DomainParticipant* createParticipant(const ParticipantOptions& options,
                                           detail::ParticipantHandle::AuthenticationWatch* watch) {
  const std::string where =
      "profile '" + options.profile_name + "' of '" + options.profile_file + "'";
  if (options.domain_id < 0 || options.domain_id > kMaxDomainId) {
    throw std::runtime_error("DDS domain id " + std::to_string(options.domain_id) +
                             " is outside 0.." + std::to_string(kMaxDomainId));
  }
  const std::optional<std::string> contents = readFileText(options.profile_file);
  if (!contents) {
    throw std::runtime_error("DDS profiles file '" + options.profile_file +
                             "' cannot be read");
  }
  // Refuse a template (multihost.xml) whose placeholders were not filled in:
  // Fast DDS would take "@HOST_IP@" for a host name and query DNS for it.
  const std::string& text = *contents;
  if (const std::optional<std::string> placeholder = unfilledPlaceholder(text)) {
    throw std::runtime_error("DDS profiles file '" + options.profile_file +
                             "' still has the template placeholder " + *placeholder);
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
  const auto domain = static_cast<fdds::DomainId_t>(options.domain_id);
  fdds::DomainParticipant* participant = nullptr;
  if (options.security) {
    addSecurityProperties(probe, *options.security);
    participant = factory->create_participant(domain, probe, watch, fdds::StatusMask::none());
  } else {
    participant = factory->create_participant_with_profile(domain, options.profile_name);
  }
  if (participant == nullptr) {
    throw std::runtime_error("cannot create a DDS participant from " + where +
                             " in domain " + std::to_string(options.domain_id) +
                             (options.security ? " with DDS-Security (see the log above)" : ""));
  }
  return participant;
}

}  // namespace

std::optional<std::string> secureProfileProblem(const ParticipantOptions& options) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->load_XML_profiles_file(options.profile_file) != ReturnCode::RETCODE_OK ||
      factory->get_participant_qos_from_profile(options.profile_name, qos) != ReturnCode::RETCODE_OK) {
    return std::nullopt;
  }
  using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
  if (qos.wire_protocol().builtin.discovery_config.discoveryProtocol != DiscoveryProtocol_t::SIMPLE) {
    return "profile '" + options.profile_name +
           "' uses a discovery server, which Fast DDS 2.9 cannot secure; use SIMPLE discovery "
           "(loopback.xml, multihost.xml)";
  }
  return std::nullopt;
}

std::optional<std::string> unfilledPlaceholder(const std::string& profile_text) {
  std::smatch placeholder;
  if (std::regex_search(profile_text, placeholder, std::regex("@[A-Z0-9_]+@"))) return placeholder.str();
  return std::nullopt;
}

namespace detail {

ParticipantHandle::ParticipantHandle(fdds::DomainParticipant* participant, int domain_id,
                                     std::unique_ptr<AuthenticationWatch> watch)
    : watch_(std::move(watch)), participant_(participant), domain_id_(domain_id) {}

long ParticipantHandle::authenticationFailures() const { return watch_->failures; }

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

DdsParticipant::DdsParticipant(const ParticipantOptions& options) : options_(options) {
  auto watch = std::make_unique<detail::ParticipantHandle::AuthenticationWatch>();
  fdds::DomainParticipant* participant = createParticipant(options, watch.get());
  handle_ = std::make_shared<detail::ParticipantHandle>(participant, options.domain_id, std::move(watch));
}

SenderId DdsParticipant::id() const {
  const auto& guid = handle_->get()->guid();
  SenderId id;
  std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value), id.guid.begin());
  std::copy(std::begin(guid.entityId.value), std::end(guid.entityId.value), id.guid.begin() + 12);
  return id;
}

}  // namespace ugv
