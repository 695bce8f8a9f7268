// robot_bridge as a user starts it, on the secured bus by default (docs/reliability.md): a
// participant without credentials cannot touch its e-stop, --insecure says what it opens, only
// the operator identity may write the e-stop, and a camera/radio link off loopback needs a key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "herding_dds/credentials.hpp"
#include "herding_dds/error.hpp"
#include "herding_dds/participant.hpp"
#include "herding_dds/writer.hpp"
#include "herding_dds/writer_identities.hpp"
#include "herding_msgs/msgs.hpp"
#include "herding_testing/child_process.hpp"
#include "robot_bridge/ros2_types.hpp"

namespace {

using herding_testing::ChildProcess;
using robot_bridge::Bool;
using robot_bridge::kEStopTopic;

std::string bridge_exe() {
  const char* v = std::getenv("ROBOT_BRIDGE_EXE");
  return v ? v : "";
}

class BridgeSecurity : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(::access(bridge_exe().c_str(), X_OK), 0) << "set ROBOT_BRIDGE_EXE (ctest does)";
    // This process is the rogue: no credentials, whatever the shell that ran the test set.
    ::unsetenv(herding_dds::kSecurityDirEnv);
    ::unsetenv(herding_dds::kIdentityEnv);
    char dir_template[] = "/tmp/bridge_security_XXXXXX";
    dir_ = mkdtemp(dir_template);
  }

  // A one-robot UDP fleet; ports in a gap between DDS domains' port ranges.
  std::string write_fleet(const std::string& udp) const {
    const std::string path = dir_ + "/fleet.yaml";
    std::ofstream(path) << "udp: " << udp << "\nrobots:\n  - {id: 1, role: dog, transport: udp}\n";
    return path;
  }
  std::string loopback_fleet() const {
    return write_fleet("{vision_bind: 127.0.0.1:10086, radio_target: 127.0.0.1:10087}");
  }

  // The bridge's own default: credentials from the user cache (XDG_CACHE_HOME, set by ctest
  // to the build tree's), never a folder the environment names.
  ChildProcess::Options defaults() const {
    return {{{herding_dds::kSecurityDirEnv, ""}, {herding_dds::kIdentityEnv, ""}}, ""};
  }

  std::string dir_;
};

// Tests that the bridge started without --insecure is on the secured bus: a participant
// without credentials never matches its e-stop reader, and its e-stops change nothing.
TEST_F(BridgeSecurity, SecuredByDefaultIgnoresAnUncredentialedEStop) {
  ChildProcess bridge({bridge_exe(), "--fleet", loopback_fleet(), "--stats-period-s", "0.2"},
                      defaults());
  // The first counters line: credentials made (first use) and the e-stop reader exists.
  ASSERT_TRUE(bridge.wait_for_line("estop clear", 60.0)) << bridge.output_tail();
  herding_dds::Participant rogue;
  herding_dds::Writer<Bool> estop(rogue, kEStopTopic, herding_dds::QosProfile::kEvents);
  EXPECT_FALSE(estop.wait_for_readers(1, 3.0)) << "an uncredentialed writer matched the bridge";
  for (int i = 0; i < 10; ++i) estop.write(Bool{true});
  EXPECT_FALSE(bridge.wait_for_line("estop ENGAGED", 2.0)) << bridge.output_tail();
  EXPECT_TRUE(bridge.running()) << bridge.output_tail();
}

// Tests that --insecure warns, naming the e-stop among what anyone on the network can do, and
// that the same uncredentialed e-stop then does engage it (what the secured default prevents).
TEST_F(BridgeSecurity, InsecureWarnsAndObeysAnyone) {
  ChildProcess bridge(
      {bridge_exe(), "--fleet", loopback_fleet(), "--stats-period-s", "0.2", "--insecure"},
      defaults());
  EXPECT_TRUE(bridge.wait_for_line(
      "robot_bridge: WARNING: --insecure: .*Anyone .* can engage and clear the e-stop", 20.0))
      << bridge.output_tail();
  herding_dds::Participant rogue;
  herding_dds::Writer<Bool> estop(rogue, kEStopTopic, herding_dds::QosProfile::kEvents);
  ASSERT_TRUE(estop.wait_for_readers(1, 20.0)) << bridge.output_tail();
  estop.write(Bool{true});
  EXPECT_TRUE(bridge.wait_for_line("estop ENGAGED", 10.0)) << bridge.output_tail();
}

// Tests that a camera/radio link on a non-loopback address without udp.auth_key_file is
// refused at start, by the bridge and by the emulator, with the field and the reason.
TEST_F(BridgeSecurity, NonLoopbackLinkWithoutKeyIsRefused) {
  const std::string fleet = write_fleet(
      "{vision_bind: 0.0.0.0:10086, radio_target: 127.0.0.1:10087, allow_non_loopback: true}");
  const char* emulator = std::getenv("ROBOT_BRIDGE_EMULATOR_EXE");
  ASSERT_NE(emulator, nullptr);
  for (const std::string& exe : {bridge_exe(), std::string(emulator)}) {
    ChildProcess p({exe, "--fleet", fleet}, defaults());
    EXPECT_EQ(p.wait_exit(30.0), 2) << exe << "\n" << p.output_tail();
    EXPECT_TRUE(
        p.wait_for_line("udp.auth_key_file: required on a non-loopback link .*forge "
                        "camera frames and drive the robots",
                        1.0))
        << exe << "\n"
        << p.output_tail();
  }
}

// Tests that of the project's identities only the operator may write the e-stop: a dog's
// credentials cannot create an e-stop writer (its permissions do not grant the topic).
TEST_F(BridgeSecurity, OnlyTheOperatorMayWriteTheEStop) {
  const std::string dir = herding_dds::security_dir_or_default("");
  herding_dds::ensure_identities(dir, {"operator", "dog_1"}, {1});
  {
    herding_dds::Participant dog(std::nullopt, herding_dds::SecurityFiles{dir, "dog_1"});
    try {
      herding_dds::Writer<Bool> refused(dog, kEStopTopic, herding_dds::QosProfile::kEvents);
      ADD_FAILURE() << "dog_1 created an e-stop writer";
    } catch (const herding_dds::DdsError& e) {
      EXPECT_EQ(e.code(), DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) << e.what();
    }
  }
  herding_dds::Participant op(std::nullopt, herding_dds::SecurityFiles{dir, "operator"});
  EXPECT_NO_THROW(herding_dds::Writer<Bool>(op, kEStopTopic, herding_dds::QosProfile::kEvents));
}

// Tests that the bridge takes a dog's commands only from that dog's identity: the sheep's
// valid key commanding dog 1 is refused and counted, dog_1's own key is obeyed
// (docs/reliability.md, "One identity per robot"). One identity per process at a time.
TEST_F(BridgeSecurity, OnlyTheDogsOwnIdentityCommandsIt) {
  ChildProcess bridge({bridge_exe(), "--fleet", loopback_fleet(), "--stats-period-s", "0.2"},
                      defaults());
  ASSERT_TRUE(bridge.wait_for_line("estop clear", 60.0)) << bridge.output_tail();
  const std::string dir = herding_dds::security_dir_or_default("");
  herding_dds::ensure_identities(dir, {"sheep", "dog_1"}, {1});
  auto command_dog_1 = [&](const std::string& identity) {
    herding_dds::Participant p(std::nullopt, herding_dds::SecurityFiles{dir, identity});
    herding_dds::Writer<herding_msgs::VelocityCommand> w(
        p, herding_msgs::topics::kVelocityCommand, herding_dds::QosProfile::kCommands, {}, {},
        herding_dds::Batching::kOff, herding_dds::identity_partitions(identity));
    ASSERT_TRUE(w.wait_for_readers(1, 20.0)) << identity << "\n" << bridge.output_tail();
    herding_msgs::VelocityCommand c{};
    c.robot_id = 1;
    c.linear = 0.05;
    for (int i = 0; i < 10; ++i) w.write(c);
    ASSERT_TRUE(w.wait_for_acks(10.0)) << identity;
  };
  command_dog_1("sheep");
  EXPECT_TRUE(bridge.wait_for_line("commands 0 wrong_identity 10 ", 10.0)) << bridge.output_tail();
  command_dog_1("dog_1");
  EXPECT_TRUE(bridge.wait_for_line("commands 10 wrong_identity 10 ", 10.0)) << bridge.output_tail();
}

}  // namespace
