#include "herding_dds/credentials.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace {

// A fresh user cache for each test: credentials are made there on first use.
class Credentials : public ::testing::Test {
 protected:
  void SetUp() override {
    cache_ = ::testing::TempDir() + "credentials_cache_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(cache_);
    ::setenv("XDG_CACHE_HOME", cache_.c_str(), 1);
    ::unsetenv(herding_dds::kSecurityDirEnv);
    ::unsetenv(herding_dds::kIdentityEnv);
  }
  void TearDown() override { std::filesystem::remove_all(cache_); }
  std::string cache_;
};

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

}  // namespace

// Tests that a program without --insecure gets the user cache's credentials, made on first
// use, and that every participant it creates will present them (the variables are set).
TEST_F(Credentials, ProgramGetsTheCacheCredentialsMadeOnFirstUse) {
  herding_dds::ProgramSecurity s{"robot_bridge", "world", {}, false, "drive the fleet"};
  const auto files = herding_dds::secure_this_program(s);
  ASSERT_TRUE(files.has_value());
  EXPECT_EQ(files->dir, cache_ + "/herding/dds-security");
  EXPECT_EQ(files->identity, "world");
  EXPECT_NO_THROW(herding_dds::check_security_files(*files));
  EXPECT_EQ(std::string(env(herding_dds::kSecurityDirEnv)), files->dir);
  EXPECT_EQ(std::string(env(herding_dds::kIdentityEnv)), "world");
}

// Tests that the identity and folder the environment names (experiment_runner's children) win
// over the program's own, and that a dog's identity is made with its id.
TEST_F(Credentials, TheEnvironmentsFolderAndIdentityWin) {
  const std::string dir = cache_ + "/elsewhere";
  ::setenv(herding_dds::kSecurityDirEnv, dir.c_str(), 1);
  ::setenv(herding_dds::kIdentityEnv, "dog_9", 1);
  herding_dds::ProgramSecurity s{"dog_agent", "dog_3", {9}, false, "drive dog 9"};
  const auto files = herding_dds::secure_this_program(s);
  ASSERT_TRUE(files.has_value());
  EXPECT_EQ(files->dir, dir);
  EXPECT_EQ(files->identity, "dog_9");
  EXPECT_TRUE(std::filesystem::exists(dir + "/dog_9/permissions.p7s"));
}

// Tests that --insecure unsets both variables (no participant of the program is then secured
// by an inherited environment) and warns, naming what anyone on the network can do.
TEST_F(Credentials, InsecureUnsetsTheVariablesAndWarns) {
  ::setenv(herding_dds::kSecurityDirEnv, "/some/creds", 1);
  ::setenv(herding_dds::kIdentityEnv, "world", 1);
  herding_dds::ProgramSecurity s{"robot_bridge", "world", {}, true, "engage the e-stop"};
  ::testing::internal::CaptureStderr();
  EXPECT_FALSE(herding_dds::secure_this_program(s).has_value());
  const std::string said = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(std::getenv(herding_dds::kSecurityDirEnv), nullptr);
  EXPECT_EQ(std::getenv(herding_dds::kIdentityEnv), nullptr);
  EXPECT_NE(said.find("robot_bridge: WARNING: --insecure: an unsecured DDS bus. Anyone who can "
                      "reach this network can engage the e-stop."),
            std::string::npos)
      << said;
  EXPECT_FALSE(std::filesystem::exists(cache_ + "/herding/dds-security"));
}

// Tests that a folder that cannot be made is an error naming it, not an unsecured bus.
TEST_F(Credentials, AFolderThatCannotBeMadeIsAnError) {
  try {
    herding_dds::ensure_identities("/proc/herding-creds", {"world"}, {});
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/herding-creds"), std::string::npos) << e.what();
  }
}

// Tests that a folder made before permissions named their identity's partition (no `layout`
// file) is made again on first use, certificates kept: its dogs' permissions then allow
// their partitions (docs/reliability.md, "One identity per robot").
TEST_F(Credentials, AFolderOfTheOldLayoutIsMadeAgainKeepingItsCertificates) {
  const std::string dir = cache_ + "/old";
  herding_dds::ensure_identities(dir, {"dog_3"}, {3});
  const auto read = [](const std::string& path) {
    std::ifstream f(path);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  const std::string cert = read(dir + "/dog_3/cert.pem");
  ASSERT_FALSE(cert.empty());
  std::filesystem::remove(dir + "/layout");
  std::ofstream(dir + "/dog_3/permissions.xml") << "old";
  herding_dds::ensure_identities(dir, {"dog_3"}, {3});
  EXPECT_EQ(read(dir + "/layout"), "identity-partitions\n");
  EXPECT_EQ(read(dir + "/dog_3/cert.pem"), cert);
  EXPECT_NE(read(dir + "/dog_3/permissions.xml").find("<partition>dog_3</partition>"),
            std::string::npos);
}
