// DdsParticipant: one Fast DDS DomainParticipant configured by an XML profile.
//
// The transport and discovery set-up (loopback only, several hosts, discovery
// server) lives entirely in the XML profiles of deploy/profiles/. This
// matters: Fast DDS ignores the XML profile when a participant is created
// from a modified copy of PARTICIPANT_QOS_DEFAULT, so a plain participant is
// created with create_participant_with_profile, and a secure one from the
// profile's own QoS (get_participant_qos_from_profile) plus the DDS-Security
// properties of ParticipantOptions::security, nothing else changed.
//
// Endpoint QoS (reliable, keep-all) is fixed in code by Writer/Reader
// (common/dds/endpoints.hpp); data_writer/data_reader XML profiles are not
// consulted.
//
// Lifetime: Writers and Readers share ownership of the underlying
// participant, so they may outlive the DdsParticipant object they were made
// from; the Fast DDS participant is deleted with the last of them.
#pragma once

#include <memory>
#include <atomic>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>

#include "common/dds/security.hpp"
#include "common/dds/topics.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class Topic;
}  // namespace eprosima::fastdds::dds

namespace ugv {

struct SenderId;

/// How to create a DdsParticipant.
struct ParticipantOptions {
  /// XML profiles file; relative paths are relative to the working
  /// directory. Default: the loopback-only project default, for processes
  /// started from the repository root.
  std::string profile_file = "deploy/profiles/loopback.xml";
  /// `profile_name` of the <participant> profile in that file.
  /// Default: "ugv_loopback".
  std::string profile_name = "ugv_loopback";
  /// DDS domain, 0..232 (higher ids overflow the UDP port range). Processes
  /// see each other only within one domain. Default: 0.
  int domain_id = 0;
  /// DDS-Security material (checked beforehand: checkSecurityFiles); when
  /// set, the builtin plugins authenticate, authorise and encrypt with it.
  /// Default: none, a plain participant.
  std::optional<SecurityFiles> security;
};

namespace detail {

/// Owns one fdds::DomainParticipant and the topics created on it; deletes
/// them all when destroyed. Shared by DdsParticipant, Writer and Reader.
/// Thread-safe.
class ParticipantHandle {
 public:
  /// Counts the remote participants that failed to authenticate with a
  /// secure participant (Fast DDS threads); given to create_participant.
  struct AuthenticationWatch;

  ParticipantHandle(fdds::DomainParticipant* participant, int domain_id,
                    std::unique_ptr<AuthenticationWatch> watch);
  ~ParticipantHandle();
  ParticipantHandle(const ParticipantHandle&) = delete;
  ParticipantHandle& operator=(const ParticipantHandle&) = delete;

  fdds::DomainParticipant* get() const { return participant_; }
  int domainId() const { return domain_id_; }
  /// Remote participants refused by authentication so far (0 if not secure).
  long authenticationFailures() const;

  /// The topic `name`, created on first use with the type made by
  /// `new_type` (registered once per participant). Throws
  /// std::runtime_error if `name` already exists with another type.
  fdds::Topic* topic(const std::string& name, fdds::TopicDataType* (*new_type)());

 private:
  std::unique_ptr<AuthenticationWatch> watch_;  ///< outlives participant_
  fdds::DomainParticipant* participant_;
  int domain_id_;
  std::mutex mutex_;
  std::unordered_map<std::string, fdds::Topic*> topics_;
};

}  // namespace detail

/// Why `options.profile_name` of `options.profile_file` cannot carry
/// DDS-Security, or nullopt if it can (or the profile cannot be loaded: the
/// DdsParticipant constructor says so). Fast DDS 2.9 has no secure discovery
/// server (it came with 2.10): its clients and servers abort or never
/// discover each other, so profiles that use one are refused.
std::optional<std::string> secureProfileProblem(const ParticipantOptions& options);

/// The first template placeholder ("@HOST_IP@" and the like, see
/// deploy/profiles/multihost.xml) left in a profiles file's text; nullopt if
/// none. DdsParticipant refuses such a file: Fast DDS would take the
/// placeholder for a host name and query DNS for it.
std::optional<std::string> unfilledPlaceholder(const std::string& profile_text);

/// A DDS participant created from an XML profile. Movable (a moved-from
/// object may only be destroyed or assigned to), not copyable.
class DdsParticipant {
 public:
  /// Loads `options.profile_file` and creates the participant of profile
  /// `options.profile_name` in `options.domain_id`. Throws
  /// std::runtime_error naming the file, profile or domain that failed.
  explicit DdsParticipant(const ParticipantOptions& options = {});

  int domainId() const { return handle_->domainId(); }
  const ParticipantOptions& options() const { return options_; }
  /// This participant's GUID as a SenderId: SenderId::sameParticipant() with
  /// it tells whether a sample was written by this participant.
  SenderId id() const;
  bool secure() const { return options_.security.has_value(); }
  /// Failed DDS-Security authentications of remote participants with this
  /// one so far (a participant without security counts once, one of another
  /// CA once per attempt); 0 for a plain participant.
  long authenticationFailures() const { return handle_->authenticationFailures(); }

  /// For Writer/Reader: shared ownership of the Fast DDS participant.
  const std::shared_ptr<detail::ParticipantHandle>& handle() const { return handle_; }

 private:
  ParticipantOptions options_;
  std::shared_ptr<detail::ParticipantHandle> handle_;
};

}  // namespace ugv
