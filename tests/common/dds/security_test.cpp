// checkSecurityFiles() on a PKI made by deploy/security/make_pki.sh at test
// time: the fresh material passes for each identity, and the same material
// is refused, naming the file, at times outside its certificates' validity.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include <unistd.h>

#include "common/dds/security.hpp"

namespace ugv {
namespace {

class SecurityFilesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string("/tmp/ugv_security_files_test_" + std::to_string(::getpid()));
    std::filesystem::remove_all(*dir_);
    const std::string command = "bash " UGV_SOURCE_DIR "/deploy/security/make_pki.sh " + *dir_ + " --days 10 >/dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0);
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
  }
  static std::string* dir_;
};
std::string* SecurityFilesTest::dir_ = nullptr;

TEST_F(SecurityFilesTest, FreshMaterialOfEveryIdentityPasses) {
  for (const char* identity : {"sensor", "channel", "controller", "actuator", "monitor"}) {
    EXPECT_EQ(checkSecurityFiles(securityFilesFor(*dir_, identity)), std::nullopt) << identity;
  }
}

TEST_F(SecurityFilesTest, OutsideTheValidityTheCaIsRefusedFirst) {
  const SecurityFiles files = securityFilesFor(*dir_, "controller");
  const std::time_t now = std::time(nullptr);
  constexpr std::time_t kDay = 24 * 3600;
  const std::optional<std::string> late = checkSecurityFiles(files, now + 11 * kDay);
  ASSERT_TRUE(late.has_value());
  EXPECT_EQ(late->rfind(files.identity_ca + ": CA certificate expired", 0), 0U) << *late;
  const std::optional<std::string> early = checkSecurityFiles(files, now - kDay);
  ASSERT_TRUE(early.has_value());
  EXPECT_EQ(early->rfind(files.identity_ca + ": CA certificate not valid yet", 0), 0U) << *early;
}

TEST_F(SecurityFilesTest, AnotherIdentitysPermissionsGrantNothingToThisCertificate) {
  SecurityFiles files = securityFilesFor(*dir_, "controller");
  files.permissions = securityFilesFor(*dir_, "sensor").permissions;
  const std::optional<std::string> problem = checkSecurityFiles(files);
  ASSERT_TRUE(problem.has_value());
  EXPECT_NE(problem->find(files.permissions + ": grants nothing to this certificate's subject 'CN=ugv controller"),
            std::string::npos)
      << *problem;
}

}  // namespace
}  // namespace ugv
