// The non-default profiles of deploy/profiles/, exercised on loopback:
// the multihost template with every address set to 127.0.0.1, and the
// discovery-server client against a real fastdds-tools server.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "common/dds/endpoints.hpp"
#include "common/dds/packet_header.hpp"
#include "dds_test_support.hpp"

namespace ugv {
namespace {

using namespace std::chrono_literals;
using test::forceTransportDelivery;
using test::profilePath;
using test::testDomain;
using test::uniqueTopic;

// Copy of deploy/profiles/`file` with `pattern` replaced, in /tmp.
std::string patchedProfile(const std::string& file, const std::regex& pattern,
                           const std::string& replacement) {
  std::ifstream in(profilePath(file));
  std::stringstream text;
  text << in.rdbuf();
  const std::string path = "/tmp/ugv_test_" + std::to_string(::getpid()) + "_" + file;
  std::ofstream(path) << std::regex_replace(text.str(), pattern, replacement);
  return path;
}

// One PeerStatus from `a` to `b` on a fresh topic; true if it arrived.
bool exchangeOne(const DdsParticipant& a, const DdsParticipant& b) {
  const std::string topic = uniqueTopic("profile_check");
  Writer<ugv_msgs::PeerStatus> writer(a, topic);
  Reader<ugv_msgs::PeerStatus> reader(b, topic);
  const MatchStatus matched = writer.waitForMatched(1, 5s);
  EXPECT_TRUE(matched) << matched.missing;
  if (!matched || !reader.waitForMatched(1, 5s)) return false;

  PacketStamper stamper(runId("profiles", 3));
  ugv_msgs::PeerStatus status;
  status.header(stamper.next(0));
  status.role("controller");
  status.state(ugv_msgs::RUNNING);
  status.start_epoch_ns(systemClockNs());
  EXPECT_TRUE(writer.write(status));
  if (!reader.waitForData(5s)) return false;
  const auto received = reader.takeAll();
  return received.size() == 1 && received[0] == status;
}

/// Two participants of profile `profile_name` in `file` exchange a packet
/// over the transport; the patched file is removed afterwards.
void expectExchangeThrough(const std::string& file, const std::string& profile_name) {
  ParticipantOptions options;
  options.profile_file = file;
  options.profile_name = profile_name;
  options.domain_id = testDomain();
  forceTransportDelivery();
  DdsParticipant a(options);
  DdsParticipant b(options);
  EXPECT_TRUE(exchangeOne(a, b));
  ::unlink(file.c_str());
}

TEST(DdsProfiles, MultihostTemplateWorksWithAllAddressesOnLoopback) {
  const std::string file =
      patchedProfile("multihost.xml", std::regex("@[A-Z0-9_]+_IP@"), "127.0.0.1");
  expectExchangeThrough(file, "ugv_multihost");
}

// `fast-discovery-server` is the binary `fastdds discovery` runs. The child
// gets SIGINT (a clean shutdown that removes its /dev/shm files) when the
// test ends, and also if the test process dies first.
class DiscoveryServer {
 public:
  explicit DiscoveryServer(int port) {
    pid_ = ::fork();
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGINT);
      const std::string p = std::to_string(port);
      ::execlp("fast-discovery-server", "fast-discovery-server", "-i", "0", "-l", "127.0.0.1",
               "-p", p.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  ~DiscoveryServer() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGINT);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  bool started() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
};

TEST(DdsProfiles, DiscoveryServerClientsFindEachOtherThroughTheServer) {
  // Offset 200 of the domain's 250-port block is used by no RTPS participant.
  const int port = 7400 + 250 * testDomain() + 200;
  const std::string file = patchedProfile(
      "discovery_server.xml", std::regex("<port>11811</port>"),
      "<port>" + std::to_string(port) + "</port>");
  DiscoveryServer server(port);
  ASSERT_TRUE(server.started());
  expectExchangeThrough(file, "ugv_ds_client");
}

}  // namespace
}  // namespace ugv
