// Secure runs (--secure, DDS-Security builtin plugins) with a PKI made at test
// time by deploy/security/make_pki.sh: a secure lock-step run equals ugv_sim
// while a plain participant in its domain sees none of its endpoints or
// samples; a participant holding the sensor's certificate cannot claim the
// controller (DDS access control refuses its writers, and its claim on the
// sensor's own status topic is refused and counted); and bad security
// material ends a process with exit 2 naming the file, before DDS starts.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/dds/endpoints.hpp"
#include "node/node_options.hpp"
#include "node/node_stats.hpp"
#include "tests/distributed/harness.hpp"
#include "tests/distributed/run_checks.hpp"
#include "tests/distributed/status_watch.hpp"

namespace ugv {
namespace {

using namespace std::chrono_literals;
using test::Children;
namespace fs = std::filesystem;

const std::vector<std::string> kShort = {"duration_s=3"};

ParticipantOptions loopback(int domain) {
  ParticipantOptions o;
  o.profile_file = std::string(UGV_SOURCE_DIR) + "/deploy/profiles/loopback.xml";
  o.domain_id = domain;
  return o;
}

std::uint64_t runIdOf(const std::vector<std::string>& sets) {
  const ScenarioArgs args{{test::scenario("circle")}, sets, std::nullopt};
  return scenarioRunId(loadScenario(args));
}

class SecureRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    pki_ = new std::string(test::freshDir("pki") + "/pki");
    test::makePki(*pki_);
  }
  static void TearDownTestSuite() { delete pki_; }
  static const std::string& pki() { return *pki_; }

 private:
  static std::string* pki_;
};
std::string* SecureRun::pki_ = nullptr;

/// Readers of a plain participant on every topic of a run.
struct Eavesdropper {
  explicit Eavesdropper(int domain) : participant(loopback(domain)) {}
  int matched() const {
    return status.matchedWriters() + sensor.matchedWriters() + sensor_frames.matchedWriters() +
           control.matchedWriters() + control_frames.matchedWriters() + applied.matchedWriters();
  }
  std::size_t samples() {
    return status.takeAll().size() + sensor.takeAll().size() + sensor_frames.takeAll().size() +
           control.takeAll().size() + control_frames.takeAll().size() + applied.takeAll().size();
  }
  DdsParticipant participant;
  test::StatusWatch status{participant};
  Reader<ugv_msgs::SensorPacket> sensor{participant};
  Reader<ugv_msgs::SensorFrame> sensor_frames{participant};
  Reader<ugv_msgs::ControlPacket> control{participant};
  Reader<ugv_msgs::ControlFrame> control_frames{participant};
  Reader<ugv_msgs::AppliedInputPacket> applied{participant};
};

TEST_F(SecureRun, LockstepEqualsSimAndAPlainParticipantSeesNothing) {
  const std::string dir = test::freshDir("secure_lockstep");
  const int domain = test::claimDomain();
  Eavesdropper plain(domain);
  Children children;
  test::startRoles(children, test::kRoles, "circle", kShort, domain, dir, {"--secure", pki()});
  const std::string expected = test::simTrajectory("circle", kShort, dir);
  long max_matched = 0;
  std::size_t samples = 0;
  for (const auto deadline = std::chrono::steady_clock::now() + 60s;
       test::rowsIn(dir + "/actuator.csv") < 300 && std::chrono::steady_clock::now() < deadline;
       std::this_thread::sleep_for(20ms)) {
    max_matched = std::max<long>(max_matched, plain.matched());
    samples += plain.samples();
  }
  ASSERT_TRUE(test::finishAndMerge(children, "circle", kShort, dir));
  samples += plain.samples();
  EXPECT_TRUE(test::readText(dir + "/trajectory.csv") == expected) << "the secure run differs from ugv_sim";
  EXPECT_EQ(max_matched, 0) << "a plain participant matched endpoints of the secure run";
  EXPECT_EQ(samples, 0U) << "a plain participant received samples of the secure run";
  const std::string metrics = test::readText(dir + "/metrics.yaml");
  EXPECT_NE(metrics.find("secure: true"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("role_contested: false"), std::string::npos) << metrics;
  for (const std::string& role : test::kRoles) {
    EXPECT_GE(readNodeStats(dir + "/" + role + ".stats.yaml").counters.at("failed_authentications"), 1)
        << role << " did not count the plain participant it refused";
  }
}

TEST_F(SecureRun, TheSensorsCertificateCannotClaimTheController) {
  const std::string dir = test::freshDir("secure_claim");
  const int domain = test::claimDomain();
  // Longer than kShort: the rogue's handshake with the actuator completes
  // about 0.85 s after the actuator starts on a quiet host, and a 3 s run
  // took only 2.4 s on a loaded one, over before any claim reached it.
  const std::vector<std::string> run = {"duration_s=10"};
  const std::uint64_t run_id = runIdOf(run);
  ParticipantOptions options = loopback(domain);
  options.security = securityFilesFor(pki(), "sensor");
  DdsParticipant rogue(options);
  // Access control refuses, in the rogue itself, every writer its
  // permissions do not grant: the controller's status topic and packets, and
  // the frames the actuator reads.
  EXPECT_THROW(Writer<ugv_msgs::PeerStatus>(rogue, statusTopic("controller")), std::runtime_error);
  EXPECT_THROW(Writer<ugv_msgs::ControlPacket>{rogue}, std::runtime_error);
  EXPECT_THROW(Writer<ugv_msgs::ControlFrame>{rogue}, std::runtime_error);
  // What it may write: its own status topic, where it claims the controller
  // from before the run starts to its end.
  WriterOptions fast{20ms};
  Writer<ugv_msgs::PeerStatus> claims(rogue, statusTopic("sensor"), fast);
  Children children;
  std::uint32_t sequence = 1;
  const auto claim = [&] { claims.write(test::claimOf("controller", run_id, sequence++, ugv_msgs::STARTING)); };
  for (int i = 0; i < 10; ++i, std::this_thread::sleep_for(20ms)) claim();
  test::startRoles(children, test::kRoles, "circle", run, domain, dir, {"--secure", pki()});
  const std::string expected = test::simTrajectory("circle", run, dir);
  for (const auto deadline = std::chrono::steady_clock::now() + 60s;
       test::rowsIn(dir + "/actuator.csv") < 1000 && std::chrono::steady_clock::now() < deadline;
       std::this_thread::sleep_for(20ms)) {
    claim();
  }
  ASSERT_TRUE(test::finishAndMerge(children, "circle", run, dir));
  EXPECT_TRUE(test::readText(dir + "/trajectory.csv") == expected) << "the rogue changed the run";
  const NodeStats actuator = readNodeStats(dir + "/actuator.stats.yaml");
  const auto refused = actuator.rejected.find(statusTopic("sensor"));
  ASSERT_NE(refused, actuator.rejected.end()) << "no claim reached the actuator:\n"
                                              << test::readText(dir + "/actuator.log");
  EXPECT_GT(refused->second.count("not_permitted") ? refused->second.at("not_permitted") : 0, 0);
  EXPECT_FALSE(actuator.role_contested);
  EXPECT_NE(test::readText(dir + "/actuator.log").find("a claim to be the controller on the sensor's status topic"),
            std::string::npos);
}

/// Each way security material can be bad, made from a good PKI in `dir`.
struct BadMaterial {
  std::string name;
  std::string file;     ///< what the message must name (relative to the PKI)
  std::string problem;  ///< and what it must say
  std::string command;  ///< shell command run in the PKI to spoil it
};

void PrintTo(const BadMaterial& bad, std::ostream* os) { *os << bad.name; }

class BadSecurityMaterial : public SecureRun, public ::testing::WithParamInterface<BadMaterial> {};

TEST_P(BadSecurityMaterial, FailsWithExitTwoNamingTheFile) {
  const BadMaterial& bad = GetParam();
  const std::string dir = test::freshDir("bad_" + bad.name);
  const std::string spoilt = dir + "/pki";
  fs::copy(pki(), spoilt, fs::copy_options::recursive);
  const std::string script = "cd '" + spoilt + "' && " + bad.command;
  ASSERT_EQ(test::runToEnd("/bin/bash", {"-c", script}, dir + "/spoil.log"), 0) << test::readText(dir + "/spoil.log");
  std::vector<std::string> args = test::scenarioArgs("circle", kShort);
  args.insert(args.end(), {"--domain", std::to_string(test::claimDomain()), "--out", dir, "--secure", spoilt});
  const std::string log = dir + "/controller.log";
  EXPECT_EQ(test::runToEnd(test::binary("ugv_controller"), args, log, 20s), 2) << test::readText(log);
  const std::string text = test::readText(log);
  EXPECT_NE(text.find(fs::absolute(spoilt + "/" + bad.file).lexically_normal().string()), std::string::npos) << text;
  EXPECT_NE(text.find(bad.problem), std::string::npos) << text;
}

// Certificates with chosen dates: `openssl ca` (x509 -req cannot backdate).
const std::string kDatedCert =
    "printf '[ca]\\ndefault_ca=c\\n[c]\\ndatabase=index.txt\\nnew_certs_dir=.\\nserial=serial\\ndefault_md=sha256\\n"
    "policy=p\\n[p]\\ncommonName=supplied\\n' > ca.cnf && : > index.txt && echo 10 > serial && "
    "openssl req -new -key controller/key.pem -subj '/C=XX/O=UGV testbed/CN=ugv controller' -out c.csr && "
    "openssl ca -batch -preserveDN -notext -config ca.cnf -cert ca.pem -keyfile ca.key -in c.csr "
    "-out controller/cert.pem ";

INSTANTIATE_TEST_SUITE_P(
    Cases, BadSecurityMaterial,
    ::testing::Values(
        BadMaterial{"other_ca", "controller/cert.pem", "not signed by the identity CA",
                    "bash " UGV_SOURCE_DIR "/deploy/security/make_pki.sh other >/dev/null && "
                    "cp other/controller/cert.pem other/controller/key.pem controller/"},
        BadMaterial{"expired", "controller/cert.pem", "certificate expired",
                    kDatedCert + "-startdate 20200101000000Z -enddate 20210101000000Z"},
        BadMaterial{"not_yet_valid", "controller/cert.pem", "certificate not valid yet",
                    kDatedCert + "-startdate 20400101000000Z -enddate 20410101000000Z"},
        BadMaterial{"tampered_permissions", "controller/permissions.p7s", "signature does not verify",
                    "sed -i 's|<topic>ugv/control_packets</topic>|<topic>ugv/applied_inputs</topic>|' "
                    "controller/permissions.p7s"},
        BadMaterial{"unsigned_permissions", "controller/permissions.p7s", "not an S/MIME signed document",
                    "cp controller/permissions.xml controller/permissions.p7s"},
        BadMaterial{"tampered_governance", "governance.p7s", "signature does not verify",
                    "sed -i 's|<enable_join_access_control>true|<enable_join_access_control>false|' "
                    "governance.p7s"},
        BadMaterial{"unsigned_governance", "governance.p7s", "not an S/MIME signed document",
                    "cp governance.xml governance.p7s"},
        BadMaterial{"missing_key", "controller/key.pem", "missing", "rm controller/key.pem"},
        BadMaterial{"foreign_key", "controller/key.pem", "not the private key of",
                    "cp sensor/key.pem controller/key.pem"}),
    [](const ::testing::TestParamInfo<BadMaterial>& info) { return info.param.name; });

TEST_F(SecureRun, APeerOfAnotherCaFailsAuthenticationAtStartUp) {
  const std::string dir = test::freshDir("secure_other_ca");
  const std::string other = dir + "/other";
  test::makePki(other);
  const std::vector<std::string> sets = {"duration_s=3", "run.startup_timeout_s=4"};
  const int domain = test::claimDomain();
  Children children;
  test::startRoles(children, {"sensor", "channel", "actuator"}, "circle", sets, domain, dir, {"--secure", pki()});
  // Consistent material of its own, so it passes its own checks.
  test::startRoles(children, {"controller"}, "circle", sets, domain, dir, {"--secure", other});
  for (const std::string& role : test::kRoles) {
    EXPECT_EQ(children.wait(role, 30s), 3) << test::readText(dir + "/" + role + ".log");
  }
  const std::string log = test::readText(dir + "/actuator.log");
  EXPECT_NE(log.find("failed DDS-Security"), std::string::npos) << log;
}

TEST_F(SecureRun, TheDiscoveryServerProfileIsRefused) {
  const std::string dir = test::freshDir("secure_ds");
  std::vector<std::string> args = test::scenarioArgs("circle", kShort);
  args.insert(args.end(), {"--out", dir, "--secure", pki(), "--profile", "deploy/profiles/discovery_server.xml"});
  EXPECT_EQ(test::runToEnd(test::binary("ugv_sensor"), args, dir + "/sensor.log", 20s), 2);
  EXPECT_NE(test::readText(dir + "/sensor.log").find("uses a discovery server"), std::string::npos)
      << test::readText(dir + "/sensor.log");
}

TEST(MakePki, RefusesToOverwriteKeysUnlessForced) {
  const std::string dir = test::freshDir("make_pki") + "/pki";
  test::makePki(dir);
  const std::string key = test::readText(dir + "/controller/key.pem");
  const std::string script = std::string(UGV_SOURCE_DIR) + "/deploy/security/make_pki.sh";
  EXPECT_EQ(test::runToEnd("/bin/bash", {script, dir}, dir + ".again.log"), 2);
  EXPECT_NE(test::readText(dir + ".again.log").find("refusing to overwrite"), std::string::npos);
  EXPECT_EQ(test::readText(dir + "/controller/key.pem"), key);
  test::makePki(dir, {"--force"});
  EXPECT_NE(test::readText(dir + "/controller/key.pem"), key);
}

}  // namespace
}  // namespace ugv
