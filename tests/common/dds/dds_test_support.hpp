// Shared set-up of the DDS tests: domain ids and topic names that keep
// concurrent test runs on one host apart, and the project's profiles.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "common/dds/participant.hpp"

namespace ugv::test {

/// Base domain of this test process: $UGV_DDS_TEST_DOMAIN if set (0..231),
/// else derived from the PID. The isolation test also uses base + 1.
inline int testDomain() {
  if (const char* env = std::getenv("UGV_DDS_TEST_DOMAIN")) return std::atoi(env) % 232;
  return static_cast<int>(::getpid() % 232);
}

/// A topic name unique to this process, so that two runs that happen to
/// share a domain still never exchange samples.
inline std::string uniqueTopic(const std::string& name) {
  return "ugv_test/" + name + "_" + std::to_string(::getpid());
}

inline std::string profilePath(const std::string& file) {
  return std::string(UGV_SOURCE_DIR) + "/deploy/profiles/" + file;
}

/// Turns off intraprocess delivery for this process (see
/// no_intraprocess.xml), so in-process peers really use the transport.
inline void forceTransportDelivery() {
  static std::once_flag once;
  std::call_once(once, [] {
    const std::string file = std::string(UGV_SOURCE_DIR) + "/tests/common/dds/no_intraprocess.xml";
    if (eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(
            file) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot load " + file);
    }
  });
}

/// The project default profile in `domain`, intraprocess delivery off.
inline ParticipantOptions loopbackOptions(int domain) {
  forceTransportDelivery();
  ParticipantOptions options;
  options.profile_file = profilePath("loopback.xml");
  options.profile_name = "ugv_loopback";
  options.domain_id = domain;
  return options;
}

}  // namespace ugv::test
